// A -parallel run's particles on one process: owned particles and a one-radius halo, see
// sph/parallel/DistributedSystem.hpp.
#include "sph/parallel/DistributedSystem.hpp"

#include "sph/core/Error.hpp"
#include "sph/parallel/ExchangePlan.hpp"
#include "sph/parallel/Migration.hpp"
#include "sph/particles/NeighbourList.hpp"
#include "SetFields.hpp"

#include <algorithm>
#include <set>
#include <type_traits>
#include <array>
#include <cmath>
#include <cstring>

namespace sph {

namespace {

// A fluid particle's cost in the decomposition relative to a wall particle's. (damBreak2D at dx
// 0.005 on 2 processes: 2, 4, 8 and 16 ran within the machine's noise of each other; 1, the count
// alone, gave one process 1.8 times the other's fluid at dx 0.01.)
const long long fluidWeight = 4;

// Keeps the particles whose owner is `rank`, in their order.
template <int Dim>
void keepOwned(ParticleSet<Dim>& set, int rank)
{
    const std::vector<int>& owner = set.integer("owner");
    std::vector<std::size_t> kept;
    kept.reserve(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) {
        if (owner[i] == rank) kept.push_back(i);
    }
    if (kept.size() != set.size()) set.permute(kept);
}

// The bytes of a record of ExchangePlan::exchangeColumns.
std::size_t recordBytes(const std::vector<ExchangePlan::Column>& columns)
{
    std::size_t record = 0;
    for (const auto& c : columns) record += c.bytes;
    return record;
}

// The fields of `set` whose flag in `use` (forEachField's order) is set, from `count` received
// records of exchangeColumns: each such field is resized to first + count and gets the records'
// values from entry `first` on. The others are left alone, or emptied if clearUnused.
template <int Dim>
void unpackRecords(ParticleSet<Dim>& set, const std::vector<long long>& use, const std::vector<unsigned char>& got,
                   std::size_t record, std::size_t first, std::size_t count, bool clearUnused)
{
    std::size_t offset = 0, k = 0;
    parallel::forEachField(set, [&](const std::string&, auto& field) {
        if (use[k++] == 0) {
            if (clearUnused) field.clear();
            return;
        }
        using T = std::decay_t<decltype(field[0])>;
        field.resize(first + count);
        for (std::size_t j = 0; j < count; ++j) std::memcpy(static_cast<void*>(&field[first + j]), got.data() + j * record + offset, sizeof(T));
        offset += sizeof(T);
    });
}

// Appends the halo's copies of every field of `set` (whose fields hold its owned particles), or
// refreshes them (fields of owned + halo entries). Collective: a field is exchanged if it is in
// use on some process (a built-in field may be empty everywhere), so that every process makes
// the same exchanges.
template <int Dim>
void updateHalo(ParticleSet<Dim>& set, const HaloExchange<Dim>& halo, const Communicator& comm)
{
    std::vector<long long> used;
    parallel::forEachField(set, [&](const std::string&, auto& field) { used.push_back((long long)field.size()); });
    comm.sum(used);
    // Every field in use in one message round (a record a particle): the fields' values, in
    // forEachField's order.
    std::vector<ExchangePlan::Column> columns;
    std::size_t k = 0;
    parallel::forEachField(set, [&](const std::string&, auto& field) {
        if (used[k++] == 0) return;
        // A field the solver made after the rebuild holds zeros for the halo: resize it to owned
        // entries only, as at a rebuild.
        if (field.size() != halo.owned() && field.size() != halo.owned() + halo.size()) field.resize(halo.owned());
        columns.push_back({field.data(), sizeof(field[0])});
    });
    if (columns.empty()) return;
    const std::vector<unsigned char> got = halo.plan().exchangeColumns(columns);
    unpackRecords(set, used, got, recordBytes(columns), halo.owned(), halo.size(), false);
}

// The master's names on every process (collective).
std::vector<std::string> masterNames(const std::vector<std::string>& names, const Communicator& comm)
{
    std::vector<char> packed;
    if (comm.master()) {
        for (const std::string& n : names) packed.insert(packed.end(), n.c_str(), n.c_str() + n.size() + 1);
    }
    std::vector<std::vector<char>> send(std::size_t(comm.size()));
    if (comm.master()) send.assign(std::size_t(comm.size()), packed);
    const std::vector<char> got = comm.exchange(send);
    std::vector<std::string> out;
    for (std::size_t at = 0; at < got.size(); at += out.back().size() + 1) out.emplace_back(got.data() + at);
    return out;
}

// The owned particles' fields in `fields` on the master, in rank order (collective). The set
// there has every field of `set` (the same on every process: updateHalo relies on it too), the
// others empty.
template <int Dim>
ParticleSet<Dim> gatherFields(ParticleSet<Dim>& set, const std::set<std::string>& fields, const Communicator& comm)
{
    const std::vector<int>& owner = set.integer("owner");
    std::vector<std::vector<std::size_t>> lists(std::size_t(comm.size()));
    for (std::size_t i = 0; i < set.size(); ++i) {
        if (owner[i] == comm.rank()) lists[0].push_back(i);
    }
    const ExchangePlan plan(lists, set.size(), comm);
    ParticleSet<Dim> out(set.name());
    for (auto& kv : set.scalarFields()) if (set.hasScalar(kv.first)) out.scalar(kv.first);
    for (auto& kv : set.vectorFields()) if (set.hasVector(kv.first)) out.vector(kv.first);
    for (auto& kv : set.integerFields()) if (set.hasInteger(kv.first)) out.integer(kv.first);
    // The wanted fields that some process has values of, in one message round: a record a
    // particle, the fields' values in forEachField's order (zeros where a process lacks them).
    std::vector<long long> has;
    parallel::forEachField(set, [&](const std::string& name, auto& field) {
        has.push_back(fields.count(name) && !field.empty() ? 1 : 0);
    });
    comm.sum(has);
    std::vector<ExchangePlan::Column> columns;
    std::vector<std::vector<unsigned char>> zeros; // for a field this process lacks (the system untouched)
    std::size_t k = 0;
    parallel::forEachField(set, [&](const std::string&, auto& field) {
        if (has[k++] == 0) return;
        if (field.size() == set.size()) {
            columns.push_back({field.data(), sizeof(field[0])});
        } else {
            zeros.emplace_back(set.size() * sizeof(field[0]), 0); // all-zero bytes: 0 of every type here
            columns.push_back({zeros.back().data(), sizeof(field[0])});
        }
    });
    const std::vector<unsigned char> got = plan.exchangeColumns(columns);
    unpackRecords(out, has, got, recordBytes(columns), 0, plan.received(), true);
    return out;
}

} // namespace

template <int Dim>
DistributedSystem<Dim>::DistributedSystem(FluidSystem<Dim>& system, Real width, DecompositionSettings::Method method,
                                          const Communicator& comm, Real haloSkin, Real sortCell,
                                          Real maxImbalance)
    : s_(system), width_(width), method_(method), comm_(comm), haloSkin_(haloSkin), sortCell_(sortCell),
      maxImbalance_(maxImbalance)
{
    if (!(width > 0) || !std::isfinite(width)) {
        throw Error("DistributedSystem: the halo width must be positive and finite (three kernel radii "
                    "plus the step's drift), not " + std::to_string(width));
    }
    if (!(maxImbalance >= 1)) {
        throw Error("DistributedSystem: the largest imbalance must be at least 1, not " + std::to_string(maxImbalance));
    }
    if (!(haloSkin >= 0) || !std::isfinite(haloSkin)) {
        throw Error("DistributedSystem: the halo skin must be at least 0 and finite, not " + std::to_string(haloSkin));
    }
    redistribute();
    addHalo();
}

template <int Dim>
bool DistributedSystem<Dim>::beforeStep()
{
    if (haloSkin_ > 0 && !movedTooFar()) {
        refreshHalo();
        return false;
    }
    dropHalo();
    redistribute();
    addHalo();
    return true;
}

template <int Dim>
bool DistributedSystem<Dim>::movedTooFar() const
{
    const std::vector<Vec<Dim>>& x = s_.fluid.position;
    Real moved2 = 0.0;
    for (std::size_t i = 0; i < xBuilt_.size(); ++i) moved2 = std::max(moved2, (x[i] - xBuilt_[i]).squaredNorm());
    return 4.0 * comm_.max(moved2) >= haloSkin_ * haloSkin_;
}

template <int Dim>
void DistributedSystem<Dim>::refreshHalo()
{
    auto& f = s_.fluid;
    std::vector<Real>& rate = f.scalar("densityRate"); // (the solver's field; made here if it is not yet)
    fill(fluidHalo_, {{f.position.data(), sizeof(Vec<Dim>)},
                      {f.velocity.data(), sizeof(Vec<Dim>)},
                      {f.density.data(), sizeof(Real)},
                      {rate.data(), sizeof(Real)}});
}

template <int Dim>
void DistributedSystem<Dim>::fill(const HaloExchange<Dim>& halo, const std::vector<Array>& arrays) const
{
    // One record a particle: the arrays' values one after another, written back at each array's
    // halo entries.
    std::vector<ExchangePlan::Column> columns;
    for (const Array& a : arrays) columns.push_back({a.data, a.bytes});
    const std::vector<unsigned char> got = halo.plan().exchangeColumns(columns);
    const std::size_t record = recordBytes(columns), owned = halo.owned();
    std::size_t offset = 0;
    for (const Array& a : arrays) {
        unsigned char* out = static_cast<unsigned char*>(a.data) + owned * a.bytes;
        for (std::size_t j = 0; j < halo.size(); ++j) std::memcpy(out + j * a.bytes, got.data() + j * record + offset, a.bytes);
        offset += a.bytes;
    }
}

template <int Dim>
void DistributedSystem<Dim>::dropHalo()
{
    keepOwned(s_.fluid, comm_.rank());
    keepOwned(s_.wall, comm_.rank());
}

template <int Dim>
std::string DistributedSystem<Dim>::summary() const
{
    const std::size_t f = ownedFluid(), w = ownedWall();
    const std::array<long long, 4> mine{(long long)f, (long long)w, (long long)(s_.fluid.size() - f),
                                        (long long)(s_.wall.size() - w)};
    std::string out;
    int r = 0;
    for (const auto& n : comm_.allGather(mine)) {
        out += "  process " + std::to_string(r++) + ": " + std::to_string(n[0]) + " fluid + " + std::to_string(n[1])
               + " wall particles, halo " + std::to_string(n[2]) + " + " + std::to_string(n[3]) + "\n";
    }
    return out;
}

template <int Dim>
void DistributedSystem<Dim>::maxima(Real& vmax2, Real& amax2) const
{
    const ParticleSet<Dim>& f = s_.fluid;
    const std::vector<int>& owner = f.integer("owner");
    const std::vector<Vec<Dim>>* a = f.hasVector("acceleration") ? &f.vector("acceleration") : nullptr;
    std::vector<Real> m{0.0, 0.0};
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (owner[i] != comm_.rank()) continue;
        m[0] = std::max(m[0], f.velocity[i].squaredNorm());
        if (a) m[1] = std::max(m[1], (*a)[i].squaredNorm());
    }
    comm_.max(m);
    vmax2 = m[0];
    amax2 = m[1];
}

// A particle's weight in the decomposition: its base cost (a fluid particle 4 wall particles)
// times its measured cost factor, in units of 1/1024.
long long weightOf(long long base, Real cost) { return std::max(1LL, std::llround(1024.0 * Real(base) * cost)); }

template <int Dim>
void DistributedSystem<Dim>::balance()
{
    // The work each process measured since the last decomposition, and its particles' weight
    // then: if the busiest took more than maxImbalance times the mean, each process multiplies
    // its particles' cost factors (field `cost`, which migrates with them) by what a unit of its
    // weight cost, relative to the mean: a region of more pairs per particle, or a slower core,
    // gets a smaller subdomain. Below the threshold the factors stay (the timings are noisy).
    std::vector<Real>& fc = s_.fluid.scalar("cost");
    std::vector<Real>& wc = s_.wall.scalar("cost");
    for (std::vector<Real>* c : {&fc, &wc}) {
        for (Real& x : *c) if (!(x > 0)) x = 1.0; // new particles: the base cost
    }
    Real mine = 0.0;
    for (std::size_t i = 0; i < fc.size(); ++i) mine += Real(fluidWeight) * fc[i];
    for (Real x : wc) mine += x;
    const std::vector<std::array<Real, 2>> all = comm_.allGather(std::array<Real, 2>{work_, mine});
    work_ = 0.0;
    Real busiest = 0.0, total = 0.0, weight = 0.0;
    for (const auto& a : all) {
        busiest = std::max(busiest, a[0]);
        total += a[0];
        weight += a[1];
    }
    if (!(total > 0) || !(weight > 0)) return; // nothing measured yet
    imbalance_ = busiest * Real(all.size()) / total;
    if (imbalance_ <= maxImbalance_) return;
    const auto& me = all[std::size_t(comm_.rank())];
    // Bounded, so that one noisy measurement cannot starve a process.
    const Real relative = me[1] > 0 && me[0] > 0 ? std::clamp((me[0] / me[1]) / (total / weight), 0.25, 4.0) : 1.0;
    for (std::vector<Real>* c : {&fc, &wc}) {
        for (Real& x : *c) x *= relative;
    }
    ++rebalances_;
}

template <int Dim>
void DistributedSystem<Dim>::redistribute()
{
    // The fluid and the walls together, so that a subdomain's walls are those next to its fluid
    // (its box stays small); wall ids are shifted past the fluid's to keep the ids unique.
    const Index wallOffset = Index(comm_.max(Real(s_.fluid.id.empty() ? 0 : *std::max_element(
                                                       s_.fluid.id.begin(), s_.fluid.id.end())))) + 1;
    std::vector<Vec<Dim>> x(s_.fluid.position);
    x.insert(x.end(), s_.wall.position.begin(), s_.wall.position.end());
    std::vector<Index> ids(s_.fluid.id);
    for (Index id : s_.wall.id) ids.push_back(id + wallOffset);
    // Weighted by cost: a wall particle is a source in its fluid neighbours' pair loops, and a
    // target only of the pressure extrapolation; a fluid particle, the target of every loop.
    balance();
    std::vector<long long> weight;
    weight.reserve(x.size());
    for (Real c : s_.fluid.scalar("cost")) weight.push_back(weightOf(fluidWeight, c));
    for (Real c : s_.wall.scalar("cost")) weight.push_back(weightOf(1, c));
    const std::vector<int> part = decompose<Dim>(x, ids, weight, comm_.size(), method_, comm_);
    const std::size_t nf = s_.fluid.size();
    migrate(s_.fluid, std::vector<int>(part.begin(), part.begin() + std::ptrdiff_t(nf)), comm_);
    migrate(s_.wall, std::vector<int>(part.begin() + std::ptrdiff_t(nf), part.end()), comm_);
    for (ParticleSet<Dim>* set : {&s_.fluid, &s_.wall}) {
        std::vector<int>& owner = set->integer("owner");
        std::fill(owner.begin(), owner.end(), comm_.rank());
    }
}

template <int Dim>
void DistributedSystem<Dim>::addHalo()
{
    // The owned particles in cell order first (they stay in it until the next rebuild), so that
    // the halo lists index them as the pair loops will.
    if (sortCell_ > 0) {
        if (s_.fluid.size() > 0) sortByCell(s_.fluid, sortCell_);
        if (s_.wall.size() > 0) sortByCell(s_.wall, sortCell_);
    }
    const std::vector<Box<Dim>> boxes = gatherBoxes(boundingBox<Dim>({&s_.fluid.position, &s_.wall.position}), comm_);
    fluidHalo_ = HaloExchange<Dim>(s_.fluid.position, boxes, width_ + haloSkin_, comm_);
    wallHalo_ = HaloExchange<Dim>(s_.wall.position, boxes, width_ + haloSkin_, comm_);
    xBuilt_ = s_.fluid.position;
    updateHalo(s_.fluid, fluidHalo_, comm_);
    updateHalo(s_.wall, wallHalo_, comm_);
    ++rebuilds_;
}

template <int Dim>
FluidSystem<Dim> DistributedSystem<Dim>::gathered() const
{
    FluidSystem<Dim> all = owned();
    for (ParticleSet<Dim>* set : {&all.fluid, &all.wall}) {
        migrate(*set, std::vector<int>(set->size(), 0), comm_);
        std::vector<std::size_t> order(set->size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return set->id[a] < set->id[b]; });
        set->permute(order);
    }
    return all;
}

template <int Dim>
FluidSystem<Dim> DistributedSystem<Dim>::owned() const
{
    FluidSystem<Dim> mine = s_;
    keepOwned(mine.fluid, comm_.rank());
    keepOwned(mine.wall, comm_.rank());
    return mine;
}

template <int Dim>
void DistributedSystem<Dim>::selectGatheredFields(const std::vector<std::string>& fields)
{
    const std::vector<std::string> names = masterNames(fields, comm_);
    selected_ = std::set<std::string>(names.begin(), names.end());
}

template <int Dim>
FluidSystem<Dim> DistributedSystem<Dim>::gatheredSelected() const
{
    FluidSystem<Dim> all;
    all.fluid = gatherFields(s_.fluid, selected_, comm_);
    all.wall = gatherFields(s_.wall, selected_, comm_);
    all.time = s_.time;
    all.step = s_.step;
    all.dt = s_.dt;
    all.dx = s_.dx;
    all.rho0 = s_.rho0;
    all.gravity = s_.gravity;
    all.periodic = s_.periodic;
    return all;
}

template class DistributedSystem<1>;
template class DistributedSystem<2>;
template class DistributedSystem<3>;

} // namespace sph
