// The communicator's exchanges and the exchange plan on one process, where they are the identity
// (a plan can still reorder what a process sends itself); their errors; which types travel as
// bytes. Over 2 and 3 processes: test/mpi/testMpiHalo.cpp and testMpiMigration.cpp.
#include "sph/core/Error.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/ExchangePlan.hpp"

#include <gtest/gtest.h>

#include <array>

using namespace sph;

static_assert(IsBitwise<Real>::value && IsBitwise<Index>::value && IsBitwise<int>::value);
static_assert(IsBitwise<Vec<3>>::value && IsBitwise<Mat<2>>::value && IsBitwise<std::array<Real, 4>>::value);
static_assert(!IsBitwise<Eigen::VectorXd>::value && !IsBitwise<std::vector<Real>>::value);

TEST(ParallelExchange, SerialCommunicatorIsTheIdentity)
{
    const Communicator& self = Communicator::self();
    std::vector<std::size_t> counts;
    const std::vector<Vec<2>> sent{{1.0, 2.0}, {3.0, 4.0}};
    EXPECT_EQ(self.exchange(std::vector<std::vector<Vec<2>>>{sent}, &counts), sent);
    EXPECT_EQ(counts, (std::vector<std::size_t>{2}));
    EXPECT_EQ(self.exchangeCounts({7}), (std::vector<std::size_t>{7}));
    EXPECT_EQ(self.allGather(std::array<Real, 2>{0.5, -1.0}), (std::vector<std::array<Real, 2>>{{0.5, -1.0}}));
    EXPECT_THROW(self.exchange(std::vector<std::vector<int>>(2)), Error); // two arrays, one process
    const int one = 1;
    int back = 0;
    EXPECT_THROW(self.exchange(&one, {1}, &back, {0}), Error); // sent 1 to itself, expects 0
}

TEST(ParallelExchange, PlanOnOneProcess)
{
    const Communicator& self = Communicator::self();
    const ExchangePlan plan({{2, 0, 2}}, 3, self); // reordered, one entry twice
    EXPECT_EQ(plan.sent(), 3u);
    EXPECT_EQ(plan.received(), 3u);
    EXPECT_EQ(plan.exchange(std::vector<Index>{10, 11, 12}), (std::vector<Index>{12, 10, 12}));
    EXPECT_THROW(plan.exchange(std::vector<Index>{10}), Error); // shorter than the plan's arrays
    EXPECT_THROW(ExchangePlan({{3}}, 3, self), Error);          // entry outside the arrays
    EXPECT_THROW(ExchangePlan({{0}, {0}}, 3, self), Error);     // two lists, one process
    const ExchangePlan none;
    EXPECT_EQ(none.received(), 0u);
    EXPECT_TRUE(none.exchange(std::vector<Real>{}).empty());
}
