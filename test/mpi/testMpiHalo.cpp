// The halo over 2 and 3 processes, on jittered 2D and 3D lattices (fluid on a wall layer) spread
// by rcb and by sfc, migrated to their subdomains: for every particle, the neighbours each process
// finds among its own particles and its halo are, by id, exactly those one process finds among
// all particles, with the width the radius itself, and again after the particles have moved by
// less than half the skin (lists kept, fields exchanged again); halo values are the owners' bit
// for bit (Real, Vec, Index, int, Mat), come once each, by source process then source order; an
// empty process has no halo and is in no one's.
#include "MpiParticles.hpp"

#include "sph/parallel/Decomposition.hpp"
#include "sph/parallel/Halo.hpp"
#include "sph/parallel/Migration.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

using namespace sph;
using namespace sph::test;
using Method = DecompositionSettings::Method;

namespace {

const Real radius = 2.0; // 2 dx: a kernel of support 2h, h = dx
const Real skin = 0.3;

// A displacement of less than skin / 2, a function of the id.
template <int Dim>
Vec<Dim> moveOf(Index id)
{
    Vec<Dim> v;
    for (int d = 0; d < Dim; ++d) v[d] = valueOf(id, 60 + d) - std::floor(valueOf(id, 60 + d)) - 0.5;
    return v * (0.99 * skin / std::sqrt(Real(Dim)));
}

template <int Dim>
std::vector<Vec<Dim>> concat(const std::vector<Vec<Dim>>& a, const std::vector<Vec<Dim>>& b)
{
    std::vector<Vec<Dim>> out(a);
    out.insert(out.end(), b.begin(), b.end());
    return out;
}

// The one-process answer: the ids of the neighbours of every particle among all (id = index).
template <int Dim>
std::vector<std::vector<Index>> oneProcess(const std::vector<Vec<Dim>>& all)
{
    const NeighbourList list = findNeighbours<Dim>(all, radius);
    std::vector<std::vector<Index>> out(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) out[i].assign(list.begin(i), list.end(i));
    return out;
}

// How many of this process's particles have other neighbours (by id) among their own and the
// halo than `expected`.
template <int Dim>
long long wrongNeighbours(const ParticleSet<Dim>& fluid, const ParticleSet<Dim>& wall,
                          const std::vector<Vec<Dim>>& fluidX, const std::vector<Vec<Dim>>& wallX,
                          const std::vector<Index>& fluidIds, const std::vector<Index>& wallIds,
                          const std::vector<std::vector<Index>>& expected)
{
    const std::vector<Vec<Dim>> sources = concat(fluidX, wallX); // owned + halo, each set
    std::vector<Index> sourceIds(fluidIds);
    sourceIds.insert(sourceIds.end(), wallIds.begin(), wallIds.end());
    std::vector<Vec<Dim>> targets(fluidX.begin(), fluidX.begin() + std::ptrdiff_t(fluid.size()));
    targets.insert(targets.end(), wallX.begin(), wallX.begin() + std::ptrdiff_t(wall.size()));
    std::vector<Index> targetIds(fluid.id);
    targetIds.insert(targetIds.end(), wall.id.begin(), wall.id.end());
    NeighbourList list;
    if (!sources.empty()) findNeighbours<Dim>(CellGrid<Dim>(sources, radius), sources, targets, radius, list);
    long long wrong = 0;
    for (std::size_t t = 0; t < targets.size(); ++t) {
        std::vector<Index> ids;
        for (std::int32_t j : list[t]) ids.push_back(sourceIds[std::size_t(j)]);
        std::sort(ids.begin(), ids.end());
        wrong += ids != expected[std::size_t(targetIds[t])];
    }
    return wrong;
}

// Where each particle of the set is, by id: (process, local index).
template <int Dim>
std::map<Index, std::pair<int, std::size_t>> locate(const ParticleSet<Dim>& set, const Communicator& comm)
{
    std::vector<std::size_t> counts;
    const std::vector<std::vector<Index>> toEveryone(std::size_t(comm.size()), set.id);
    const std::vector<Index> ids = comm.exchange(toEveryone, &counts);
    std::map<Index, std::pair<int, std::size_t>> where;
    for (std::size_t r = 0, at = 0; r < counts.size(); ++r)
        for (std::size_t i = 0; i < counts[r]; ++i, ++at) where[ids[at]] = {int(r), i};
    return where;
}

// The halo's wrong entries: each must be a particle of another process, once, by source process
// and then in the source's order, with the owner's values; x and ids are the set's owned and halo
// positions and ids, all the set's particles (ids first + k) before they moved by moveOf.
template <int Dim>
long long wrongHalo(const HaloExchange<Dim>& halo, ParticleSet<Dim>& set, const std::vector<Vec<Dim>>& x,
                    const std::vector<Index>& ids, const std::vector<Vec<Dim>>& all, Index first, bool moved,
                    const Communicator& comm)
{
    const auto where = locate(set, comm);
    long long wrong = halo.owned() != set.size() || x.size() != set.size() + halo.size() || ids.size() != x.size();
    const std::vector<Real> rho = halo.exchange(set.density);
    const std::vector<Vec<Dim>> u = halo.exchange(set.velocity);
    const std::vector<int> level = halo.exchange(set.integer("fallbackLevel"));
    std::vector<Mat<Dim>> m;
    for (Index id : set.id) m.push_back(matrixOf<Dim>(id));
    const std::vector<Mat<Dim>> mHalo = halo.exchange(m);
    std::set<Index> seen(set.id.begin(), set.id.end());
    std::pair<int, std::size_t> previous{-1, 0};
    for (std::size_t k = 0; k < halo.size() && wrong == 0; ++k) {
        const Index id = ids[set.size() + k];
        const Vec<Dim> expectedX = moved ? Vec<Dim>(all[std::size_t(id - first)] + moveOf<Dim>(id))
                                         : all[std::size_t(id - first)];
        wrong += !seen.insert(id).second; // once, and not an own particle
        const auto at = where.find(id);
        if (at == where.end()) return wrong + 1; // no exception: the others would wait
        const auto from = at->second;
        wrong += from.first == comm.rank() || !(previous < from); // by source, then source order
        previous = from;
        wrong += x[set.size() + k] != expectedX;
        wrong += rho[k] != valueOf(id, 2) || u[k] != vectorOf<Dim>(id, 1) || level[k] != int(id % 5)
                 || mHalo[k] != matrixOf<Dim>(id);
    }
    return wrong;
}

// The lattice on its subdomains: shared out (or all on process 0), decomposed fluid and wall
// together over `parts` subdomains, migrated.
template <int Dim>
void distribute(ParticleSet<Dim>& fluid, ParticleSet<Dim>& wall, int parts, Method method, const Communicator& comm)
{
    std::vector<Index> ids(fluid.id);
    ids.insert(ids.end(), wall.id.begin(), wall.id.end());
    const std::vector<int> owner = decompose<Dim>(concat(fluid.position, wall.position), ids, parts, method, comm);
    const auto split = owner.begin() + std::ptrdiff_t(fluid.size()); // before the fluid moves
    migrate(fluid, std::vector<int>(owner.begin(), split), comm);
    migrate(wall, std::vector<int>(split, owner.end()), comm);
}

template <int Dim>
void expectHaloComplete(int side, Method method, bool emptyLast)
{
    const Communicator& comm = Communicator::world();
    SCOPED_TRACE(std::to_string(Dim) + "D, " + (method == Method::Rcb ? "rcb" : "sfc")
                 + (emptyLast ? ", the last process empty" : ""));
    std::vector<Vec<Dim>> fluidAll, wallAll;
    lattice<Dim>(side, fluidAll, wallAll);
    const Index nFluid = Index(fluidAll.size());
    ParticleSet<Dim> fluid = share<Dim>("fluid", fluidAll, 0, comm, emptyLast ? 0 : -1);
    ParticleSet<Dim> wall = share<Dim>("wall", wallAll, nFluid, comm, emptyLast ? 0 : -1);
    const int parts = emptyLast ? comm.size() - 1 : comm.size();
    distribute(fluid, wall, parts, method, comm);
    const long long owned = (long long)(fluid.size() + wall.size());
    const long long total = (long long)(fluidAll.size() + wallAll.size());
    ASSERT_EQ(comm.sum(owned), total);
    // Each particle where the one-process decomposition puts it (ids are indices of all).
    const std::vector<Vec<Dim>> all = concat(fluidAll, wallAll);
    std::vector<Index> allIds(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) allIds[k] = Index(k);
    const std::vector<int> part = decompose<Dim>(all, allIds, parts, method, Communicator::self());
    long long misplaced = 0;
    for (const auto* ids : {&fluid.id, &wall.id})
        for (Index id : *ids) misplaced += part[std::size_t(id)] != comm.rank();
    EXPECT_EQ(comm.sum(misplaced), 0);

    for (bool moved : {false, true}) {
        SCOPED_TRACE(moved ? "moved within the skin" : "at rest, width = radius");
        const auto boxes = gatherBoxes<Dim>(boundingBox<Dim>({&fluid.position, &wall.position}), comm);
        const Real width = moved ? radius + skin : radius;
        const HaloExchange<Dim> fluidHalo(fluid.position, boxes, width, comm);
        const HaloExchange<Dim> wallHalo(wall.position, boxes, width, comm);
        std::vector<Vec<Dim>> fluidX(fluid.position), wallX(wall.position);
        std::vector<Index> fluidIds(fluid.id), wallIds(wall.id);
        fluidHalo.update(fluidX);
        wallHalo.update(wallX);
        fluidHalo.update(fluidIds);
        wallHalo.update(wallIds);
        std::vector<Vec<Dim>> fluidNow(fluidAll), wallNow(wallAll);
        if (moved) { // the lists stay; the positions move and are exchanged again
            for (std::size_t k = 0; k < fluidNow.size(); ++k) fluidNow[k] += moveOf<Dim>(Index(k));
            for (std::size_t k = 0; k < wallNow.size(); ++k) wallNow[k] += moveOf<Dim>(nFluid + Index(k));
            for (std::size_t i = 0; i < fluid.size(); ++i) fluidX[i] = fluid.position[i] += moveOf<Dim>(fluid.id[i]);
            for (std::size_t i = 0; i < wall.size(); ++i) wallX[i] = wall.position[i] += moveOf<Dim>(wall.id[i]);
            fluidHalo.update(fluidX);
            wallHalo.update(wallX);
        }
        const auto expected = oneProcess<Dim>(concat(fluidNow, wallNow));
        EXPECT_EQ(comm.sum(wrongNeighbours(fluid, wall, fluidX, wallX, fluidIds, wallIds, expected)), 0);
        EXPECT_EQ(comm.sum(wrongHalo(fluidHalo, fluid, fluidX, fluidIds, fluidAll, 0, moved, comm)), 0);
        EXPECT_EQ(comm.sum(wrongHalo(wallHalo, wall, wallX, wallIds, wallAll, nFluid, moved, comm)), 0);
        const long long halo = (long long)(fluidHalo.size() + wallHalo.size());
        if (parts > 1) {
            EXPECT_GT(comm.sum(halo), 0) << "nothing to test";
        }
        if (method == Method::Rcb && owned < total) {
            EXPECT_LT(halo, total - owned) << "the halo is not a part of the others";
        }
        if (emptyLast) { // the empty process receives nothing, and sends nothing
            const std::size_t last = std::size_t(comm.size() - 1);
            const std::size_t toLast = fluidHalo.plan().sentPerRank()[last] + wallHalo.plan().sentPerRank()[last];
            EXPECT_EQ(comm.sum((long long)toLast), 0);
            if (comm.rank() == comm.size() - 1) {
                EXPECT_EQ(halo + (long long)(fluidHalo.plan().sent() + wallHalo.plan().sent()), 0);
            }
        }
    }
}

} // namespace

TEST(MpiHalo, NeighboursAsOnOneProcess)
{
    for (Method m : {Method::Rcb, Method::Sfc}) {
        expectHaloComplete<2>(24, m, false);
        expectHaloComplete<3>(8, m, false);
    }
}

TEST(MpiHalo, WithAnEmptyProcess)
{
    for (Method m : {Method::Rcb, Method::Sfc}) {
        expectHaloComplete<2>(24, m, true);
        expectHaloComplete<3>(8, m, true);
    }
}
