// Migration on one process: the identity, bit for bit, for every field (built-in, named, and an
// unused empty one), and its errors. Over 2 and 3 processes: test/mpi/testMpiMigration.cpp.
#include "sph/core/Error.hpp"
#include "sph/parallel/Migration.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sph;

namespace {

ParticleSet<2> someParticles(std::size_t n)
{
    ParticleSet<2> set("fluid");
    set.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Real t = std::sqrt(Real(i) + 0.5); // values with every bit used
        set.position[i] = Vec<2>(t, -t / 3);
        set.velocity[i] = Vec<2>(1 / t, t * t);
        set.density[i] = 1000 + t;
        set.id[i] = Index(7 * i + 3);
        set.scalar("colour")[i] = t / 7;
        set.vector("normal")[i] = Vec<2>(t / 11, -1 / t);
        set.integer("fallbackLevel")[i] = int(i % 3);
    }
    set.pressure.clear(); // an unused built-in: stays empty
    return set;
}

} // namespace

TEST(Migration, IdentityOnOneProcess)
{
    ParticleSet<2> set = someParticles(50);
    const ParticleSet<2> before = set;
    migrate(set, std::vector<int>(set.size(), 0), Communicator::self());
    ASSERT_EQ(set.size(), before.size());
    EXPECT_EQ(set.position, before.position);
    EXPECT_EQ(set.velocity, before.velocity);
    EXPECT_EQ(set.density, before.density);
    EXPECT_EQ(set.id, before.id);
    EXPECT_TRUE(set.pressure.empty());
    EXPECT_EQ(set.scalar("colour"), before.scalar("colour"));
    EXPECT_EQ(set.vector("normal"), before.vector("normal"));
    EXPECT_EQ(set.integer("fallbackLevel"), before.integer("fallbackLevel"));

    ParticleSet<2> empty("wall");
    migrate(empty, {}, Communicator::self());
    EXPECT_EQ(empty.size(), 0u);
}

TEST(Migration, Errors)
{
    ParticleSet<2> set = someParticles(4);
    EXPECT_THROW(migrate(set, {0, 0, 1, 0}, Communicator::self()), Error); // process 1 of 1
    EXPECT_THROW(migrate(set, {0, 0, -1, 0}, Communicator::self()), Error);
    EXPECT_THROW(migrate(set, {0, 0, 0}, Communicator::self()), Error); // one owner short
    set.mass.resize(2);                                                 // neither empty nor full
    try {
        migrate(set, {0, 0, 0, 0}, Communicator::self());
        FAIL() << "no error for a field of 2 entries in a set of 4";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("field 'mass' of set 'fluid' has 2 entries for 4 particles"),
                  std::string::npos)
            << e.what();
    }
}
