// A -parallel run's particles on one process: owned particles and a three-support halo, see
// sph/parallel/DistributedSystem.hpp.
#include "sph/parallel/DistributedSystem.hpp"

#include "sph/core/Error.hpp"
#include "sph/parallel/Halo.hpp"
#include "sph/parallel/Migration.hpp"
#include "SetFields.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

namespace {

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

// Appends the halo's copies of every field of `set` (whose fields hold its owned particles).
// Collective: a field is exchanged if it is in use on some process (a built-in field may be
// empty everywhere), so that every process makes the same exchanges.
template <int Dim>
void appendHalo(ParticleSet<Dim>& set, const HaloExchange<Dim>& halo, const Communicator& comm)
{
    std::vector<long long> used;
    parallel::forEachField(set, [&](const std::string&, auto& field) { used.push_back((long long)field.size()); });
    comm.sum(used);
    std::size_t k = 0;
    parallel::forEachField(set, [&](const std::string&, auto& field) {
        if (used[k++] != 0) halo.update(field);
    });
}

} // namespace

template <int Dim>
DistributedSystem<Dim>::DistributedSystem(FluidSystem<Dim>& system, Real width, DecompositionSettings::Method method,
                                          const Communicator& comm)
    : s_(system), width_(width), method_(method), comm_(comm)
{
    if (!(width > 0) || !std::isfinite(width)) {
        throw Error("DistributedSystem: the halo width must be positive and finite (three kernel radii "
                    "plus the step's drift), not " + std::to_string(width));
    }
    redistribute();
    addHalo();
}

template <int Dim>
void DistributedSystem<Dim>::beforeStep()
{
    dropHalo();
    redistribute();
    addHalo();
}

template <int Dim>
void DistributedSystem<Dim>::dropHalo()
{
    keepOwned(s_.fluid, comm_.rank());
    keepOwned(s_.wall, comm_.rank());
}

template <int Dim>
std::size_t DistributedSystem<Dim>::ownedFluid() const
{
    const std::vector<int>& owner = s_.fluid.integer("owner");
    return std::size_t(std::count(owner.begin(), owner.end(), comm_.rank()));
}

template <int Dim>
std::size_t DistributedSystem<Dim>::ownedWall() const
{
    const std::vector<int>& owner = s_.wall.integer("owner");
    return std::size_t(std::count(owner.begin(), owner.end(), comm_.rank()));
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
    const std::vector<int> part = decompose<Dim>(x, ids, comm_.size(), method_, comm_);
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
    const std::vector<Box<Dim>> boxes = gatherBoxes(boundingBox<Dim>({&s_.fluid.position, &s_.wall.position}), comm_);
    const HaloExchange<Dim> fluidHalo(s_.fluid.position, boxes, width_, comm_);
    const HaloExchange<Dim> wallHalo(s_.wall.position, boxes, width_, comm_);
    appendHalo(s_.fluid, fluidHalo, comm_);
    appendHalo(s_.wall, wallHalo, comm_);
}

template <int Dim>
FluidSystem<Dim> DistributedSystem<Dim>::gathered() const
{
    FluidSystem<Dim> all = s_;
    for (ParticleSet<Dim>* set : {&all.fluid, &all.wall}) {
        keepOwned(*set, comm_.rank());
        migrate(*set, std::vector<int>(set->size(), 0), comm_);
        std::vector<std::size_t> order(set->size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return set->id[a] < set->id[b]; });
        set->permute(order);
    }
    return all;
}

template class DistributedSystem<1>;
template class DistributedSystem<2>;
template class DistributedSystem<3>;

} // namespace sph
