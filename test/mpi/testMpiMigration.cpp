// Migration over 2 and 3 processes: after random new owners, and from one process to all and on
// to all but one (an empty process, which takes on the named fields when particles reach it),
// every particle is on its new owner exactly once, every field (built-in, named; an unused empty
// one stays empty) arrived bit for bit, and the order is by source process, then source order.
#include "MpiParticles.hpp"

#include "sph/core/Error.hpp"
#include "sph/parallel/Migration.hpp"

#include <gtest/gtest.h>

#include <functional>

using namespace sph;
using namespace sph::test;

namespace {

// A new owner for every id, pseudo-random but a function of the id alone.
int randomOwner(Index id, int processes)
{
    return int(std::minstd_rand(std::uint_fast32_t(id + 1))() % unsigned(processes));
}

// The checks after a migration of the set `all` (ids first + k): each id on exactly one process,
// that process ownerOf(id), and every field the function of the id it was.
template <int Dim>
void expectMigrated(ParticleSet<Dim>& set, const std::vector<Vec<Dim>>& all, Index first,
                    const std::function<int(Index)>& ownerOf, const Communicator& comm)
{
    std::vector<long long> copies(all.size(), 0);
    long long wrongOwner = 0, wrongValue = 0;
    for (std::size_t i = 0; i < set.size(); ++i) {
        const Index id = set.id[i];
        if (id < first || id >= first + Index(all.size())) { // no ASSERT: the others would wait
            ++wrongValue;
            continue;
        }
        ++copies[std::size_t(id - first)];
        wrongOwner += ownerOf(id) != comm.rank();
        wrongValue += set.position[i] != all[std::size_t(id - first)];
        wrongValue += set.velocity[i] != vectorOf<Dim>(id, 1);
        wrongValue += set.density[i] != valueOf(id, 2);
        wrongValue += set.mass[i] != valueOf(id, 3);
        wrongValue += set.scalar("colour")[i] != valueOf(id, 4);
        wrongValue += set.vector("normal")[i] != vectorOf<Dim>(id, 5);
        wrongValue += set.integer("fallbackLevel")[i] != int(id % 5);
    }
    comm.sum(copies);
    long long notOnce = 0;
    for (long long c : copies) notOnce += c != 1;
    EXPECT_EQ(notOnce, 0) << "ids lost or duplicated";
    EXPECT_EQ(comm.sum(wrongOwner), 0);
    EXPECT_EQ(comm.sum(wrongValue), 0);
    EXPECT_EQ(comm.sum((long long)!set.pressure.empty()), 0) << "the unused pressure came to life";
}

template <int Dim>
void randomOwners(int side)
{
    const Communicator& comm = Communicator::world();
    std::vector<Vec<Dim>> fluid, wall;
    lattice<Dim>(side, fluid, wall);
    ParticleSet<Dim> set = share<Dim>("fluid", fluid, 0, comm);
    std::vector<int> owner;
    for (Index id : set.id) owner.push_back(randomOwner(id, comm.size()));
    migrate(set, owner, comm);
    expectMigrated<Dim>(set, fluid, 0, [&](Index id) { return randomOwner(id, comm.size()); }, comm);
    // By source process (id % size under share()), then in its order (ascending id).
    long long outOfOrder = 0;
    const auto key = [&](Index id) { return std::make_pair(id % comm.size(), id); };
    for (std::size_t i = 1; i < set.size(); ++i) outOfOrder += !(key(set.id[i - 1]) < key(set.id[i]));
    EXPECT_EQ(comm.sum(outOfOrder), 0);
}

template <int Dim>
void throughAnEmptyProcess(int side)
{
    const Communicator& comm = Communicator::world();
    std::vector<Vec<Dim>> fluid, wall;
    lattice<Dim>(side, fluid, wall);
    const Index first = Index(fluid.size());
    ParticleSet<Dim> set = share<Dim>("wall", wall, first, comm, 0); // all on process 0
    const auto toAll = [&](Index id) { return randomOwner(id, comm.size()); };
    const auto toAllButLast = [&](Index id) { return randomOwner(id, comm.size() - 1); };
    for (const auto& ownerOf : std::vector<std::function<int(Index)>>{toAll, toAllButLast}) {
        std::vector<int> owner;
        for (Index id : set.id) owner.push_back(ownerOf(id));
        migrate(set, owner, comm);
        expectMigrated<Dim>(set, wall, first, ownerOf, comm);
    }
    if (comm.rank() == comm.size() - 1) {
        EXPECT_EQ(set.size(), 0u);
    }
}

} // namespace

TEST(MpiMigration, RandomOwners)
{
    randomOwners<2>(24);
    randomOwners<3>(8);
}

TEST(MpiMigration, FromOneProcessThroughAnEmptyOne)
{
    throughAnEmptyProcess<2>(24);
    throughAnEmptyProcess<3>(8);
}

TEST(MpiMigration, AWrongOwnerStopsEveryProcess)
{
    const Communicator& comm = Communicator::world();
    std::vector<Vec<2>> fluid, wall;
    lattice<2>(6, fluid, wall);
    ParticleSet<2> set = share<2>("fluid", fluid, 0, comm);
    std::vector<int> owner(set.size(), 0);
    if (comm.rank() == 1 && !owner.empty()) owner[0] = comm.size(); // one process past the last
    EXPECT_THROW(migrate(set, owner, comm), Error);
}
