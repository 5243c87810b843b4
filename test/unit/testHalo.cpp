// The halo's pure parts, on one process: the point-box and box-box distances (exact values, empty
// boxes), the send lists (exact lists, the width boundary included, and no pair within the radius
// ever missed), and the halo on the serial communicator, which is empty. The halo over 2 and 3
// processes: test/mpi/testMpiHalo.cpp.
#include "sph/core/Error.hpp"
#include "sph/parallel/Halo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace sph;

namespace {

template <int Dim>
Box<Dim> box(const Vec<Dim>& lo, const Vec<Dim>& hi)
{
    Box<Dim> b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

const Real inf = std::numeric_limits<Real>::infinity();

} // namespace

TEST(HaloBox, PointDistanceIsExact)
{
    const Box<2> b = box<2>({0, 0}, {1, 2});
    EXPECT_EQ(squaredDistance(b, Vec<2>(0.5, 1.0)), 0.0); // inside
    EXPECT_EQ(squaredDistance(b, Vec<2>(1.0, 0.5)), 0.0); // on a face
    EXPECT_EQ(squaredDistance(b, Vec<2>(4.0, 6.0)), 25.0); // off a corner: 3, 4, 5
    EXPECT_EQ(squaredDistance(b, Vec<2>(-3.0, 1.0)), 9.0); // off a face
    const Box<3> c = box<3>({0, 0, 0}, {1, 1, 1});
    EXPECT_EQ(squaredDistance(c, Vec<3>(2.0, 3.0, -1.0)), 1.0 + 4.0 + 1.0);
    EXPECT_EQ(squaredDistance(Box<3>{}, Vec<3>(0.0, 0.0, 0.0)), inf);
    EXPECT_TRUE(Box<3>{}.empty());
    EXPECT_FALSE(c.empty());
}

TEST(HaloBox, BoxDistanceAndBoundingBox)
{
    const Box<2> a = box<2>({0, 0}, {1, 1});
    EXPECT_EQ(squaredDistance(a, box<2>({4, 5}, {6, 7})), 25.0);
    EXPECT_EQ(squaredDistance(a, box<2>({1, 0.5}, {2, 3})), 0.0); // touching
    EXPECT_EQ(squaredDistance(a, box<2>({0.2, 0.2}, {0.3, 0.3})), 0.0); // inside
    EXPECT_EQ(squaredDistance(a, Box<2>{}), inf);
    const std::vector<Vec<2>> fluid{{0.5, 2.0}, {-1.0, 0.25}}, none, wall{{3.0, -4.0}};
    const Box<2> b = boundingBox<2>({&fluid, &none, &wall});
    EXPECT_EQ(b.lo, Vec<2>(-1.0, -4.0));
    EXPECT_EQ(b.hi, Vec<2>(3.0, 2.0));
    EXPECT_TRUE(boundingBox<2>({&none}).empty());
}

TEST(HaloSendLists, ExactListsWithTheWidthIncluded)
{
    // Process 0 holds the points; 1's box is [2, 3] x [0, 1], 2's is empty, 3's is far away.
    const std::vector<Vec<2>> x{{1.0, 0.5},                         // distance 1: exactly the width
                                {1.0 - std::ldexp(1.0, -52), 0.5},  // 1 + 2^-52: just beyond
                                {2.5, 0.5},                         // inside
                                {1.4, 1.8},                         // off a corner: 0.6, 0.8 -> 1
                                {0.0, 0.0}};
    const std::vector<Box<2>> boxes{box<2>({0, 0}, {1, 1}), box<2>({2, 0}, {3, 1}), Box<2>{},
                                    box<2>({50, 50}, {51, 51})};
    const auto lists = haloSendLists<2>(x, boxes, 0, 1.0);
    ASSERT_EQ(lists.size(), 4u);
    EXPECT_TRUE(lists[0].empty()); // nothing to itself
    EXPECT_EQ(lists[1], (std::vector<std::size_t>{0, 2}));
    EXPECT_TRUE(lists[2].empty());
    EXPECT_TRUE(lists[3].empty());
    // 0.6^2 + 0.8^2 rounds above 1: points 1 and 3 only within a slightly wider halo.
    EXPECT_EQ(haloSendLists<2>(x, boxes, 0, 1.0 + 1e-12)[1], (std::vector<std::size_t>{0, 1, 2, 3}));
    EXPECT_THROW(haloSendLists<2>(x, boxes, 0, -1.0), Error);
    EXPECT_THROW(haloSendLists<2>(x, boxes, 0, std::nan("")), Error);
}

// For random clouds: every point within the radius (as the neighbour search measures it) of a
// point of the other cloud is in the list for that cloud's box, with the width the radius itself.
TEST(HaloSendLists, NeverMissAPairWithinTheWidth)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(0.0, 1.0);
    const Real r = 0.1;
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<Vec<3>> mine(300), theirs(300);
        for (auto& p : mine) p = Vec<3>(u(rng), u(rng), u(rng));
        for (auto& p : theirs) p = Vec<3>(0.5 + 0.5 * u(rng), u(rng), u(rng)); // half overlapping
        const auto lists = haloSendLists<3>(mine, {Box<3>{}, boundingBox<3>({&theirs})}, 0, r);
        std::vector<bool> listed(mine.size(), false);
        for (std::size_t i : lists[1]) listed[i] = true;
        long long missed = 0, needed = 0;
        for (std::size_t i = 0; i < mine.size(); ++i) {
            bool need = false;
            for (const auto& q : theirs) need = need || (q - mine[i]).squaredNorm() < r * r;
            needed += need;
            missed += need && !listed[i];
        }
        EXPECT_EQ(missed, 0);
        EXPECT_GT(needed, 0);
    }
}

TEST(HaloExchange, EmptyOnOneProcess)
{
    const Communicator& self = Communicator::self();
    const std::vector<Vec<2>> x{{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}};
    const auto boxes = gatherBoxes<2>(boundingBox<2>({&x}), self);
    ASSERT_EQ(boxes.size(), 1u);
    EXPECT_EQ(boxes[0].lo, Vec<2>(0.0, 0.0));
    EXPECT_EQ(boxes[0].hi, Vec<2>(2.0, 0.0));
    const HaloExchange<2> halo(x, boxes, 0.5, self);
    EXPECT_EQ(halo.owned(), 3u);
    EXPECT_EQ(halo.size(), 0u);
    EXPECT_EQ(halo.plan().sent(), 0u);
    std::vector<Real> rho{1.0, 2.0, 3.0};
    halo.update(rho);
    EXPECT_EQ(rho, (std::vector<Real>{1.0, 2.0, 3.0}));
    EXPECT_TRUE(halo.exchange(std::vector<Mat<2>>(3, Mat<2>::Identity())).empty());
    std::vector<Real> shortField{1.0};
    EXPECT_THROW(halo.update(shortField), Error);
    EXPECT_THROW(HaloExchange<2>(x, {boxes[0], boxes[0]}, 0.5, self), Error); // two boxes, one process
    const HaloExchange<3> none;
    EXPECT_EQ(none.size(), 0u);
    EXPECT_EQ(none.owned(), 0u);
}
