// Cell-list neighbour search against brute force: identical CSR pair lists (same order, same
// pairs) for uniform, clustered and far-outlier sets in 1D/2D/3D, same set and target != source;
// the strict "< radius" boundary; degenerate sets; sorting by cell; independence of the thread
// count.
#include "sph/core/Error.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <type_traits>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using sph::CellGrid;
using sph::Index;
using sph::NeighbourList;
using sph::Real;
template <int D>
using Points = std::vector<sph::Vec<D>>;

// The reference: every pair tested, with the same distance expression as the search.
template <int D>
NeighbourList bruteForce(const Points<D>& src, const Points<D>& tgt, Real radius)
{
    NeighbourList out;
    out.offsets.push_back(0);
    for (const auto& x : tgt) {
        for (std::size_t j = 0; j < src.size(); ++j)
            if ((src[j] - x).squaredNorm() < radius * radius)
                out.neighbours.push_back(std::int32_t(j));
        out.offsets.push_back(Index(out.neighbours.size()));
    }
    return out;
}

// Compares target by target so that a failure names the first wrong target.
void expectSameList(const NeighbourList& expected, const NeighbourList& actual)
{
    ASSERT_EQ(expected.size(), actual.size());
    ASSERT_EQ(actual.offsets.size(), actual.size() + 1);
    EXPECT_EQ(actual.offsets.front(), 0);
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const std::vector<std::int32_t> e(expected.begin(i), expected.end(i));
        const std::vector<std::int32_t> a(actual.begin(i), actual.end(i));
        ASSERT_EQ(e, a) << "target " << i;
    }
    EXPECT_EQ(expected.pairs(), actual.pairs());
    EXPECT_EQ(expected.offsets, actual.offsets);
}

template <int D>
NeighbourList search(const Points<D>& src, const Points<D>& tgt, Real radius, Real cellSize)
{
    const CellGrid<D> grid(src, cellSize);
    NeighbourList out;
    sph::findNeighbours(grid, src, tgt, radius, out);
    return out;
}

template <int D>
Points<D> uniform(std::size_t n, Real lo, Real hi, unsigned seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> u(lo, hi);
    Points<D> x(n);
    for (auto& p : x)
        for (int d = 0; d < D; ++d) p[d] = u(rng);
    return x;
}

// Three Gaussian blobs of different widths plus outliers far away in both directions.
template <int D>
Points<D> clustered(std::size_t n, unsigned seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<Real> g(0.0, 1.0);
    const Real centre[3] = {0.2, 0.5, 0.9};
    const Real sigma[3] = {0.01, 0.05, 0.002};
    Points<D> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t b = i % 3;
        for (int d = 0; d < D; ++d) x[i][d] = centre[b] + sigma[b] * g(rng);
    }
    x.push_back(sph::Vec<D>::Constant(1.0e6));
    x.push_back(sph::Vec<D>::Constant(-3.0e4));
    sph::Vec<D> mixed = sph::Vec<D>::Constant(0.5);
    mixed[0] = 7.0e8;
    x.push_back(mixed);
    return x;
}

// Radius giving about `neighbours` points within it for n uniform points in the unit box.
template <int D>
Real radiusFor(std::size_t n, Real neighbours)
{
    const Real pi = std::acos(-1.0);
    const Real ball = D == 1 ? 2.0 : (D == 2 ? pi : 4.0 * pi / 3.0);
    return std::pow(neighbours / (Real(n) * ball), 1.0 / D);
}

template <class DimType>
class NeighbourSearchTest : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<int, 1>, std::integral_constant<int, 2>,
                              std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(NeighbourSearchTest, Dims);

TYPED_TEST(NeighbourSearchTest, UniformSameSetMatchesBruteForce)
{
    constexpr int D = TypeParam::value;
    const auto x = uniform<D>(3000, 0.0, 1.0, 1u);
    const Real r = radiusFor<D>(x.size(), 25.0);
    const NeighbourList list = sph::findNeighbours<D>(x, r);
    expectSameList(bruteForce<D>(x, x, r), list);

    // Properties of a same-set list: self included, ascending, symmetric.
    std::set<std::pair<std::int32_t, std::int32_t>> pairs;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const auto row = list[i];
        EXPECT_TRUE(std::binary_search(row.begin(), row.end(), std::int32_t(i))) << i;
        EXPECT_TRUE(std::is_sorted(row.begin(), row.end())) << i;
        EXPECT_TRUE(std::adjacent_find(row.begin(), row.end()) == row.end()) << i;
        for (std::int32_t j : row) pairs.emplace(std::int32_t(i), j);
    }
    for (const auto& p : pairs) EXPECT_TRUE(pairs.count({p.second, p.first}));
    EXPECT_GT(list.pairs(), 10 * x.size()); // the test exercises real neighbourhoods
}

TYPED_TEST(NeighbourSearchTest, CellsLargerThanRadiusMatchBruteForce)
{
    // A grid built for the largest radius serves smaller ones.
    constexpr int D = TypeParam::value;
    const auto x = uniform<D>(2000, -2.0, 3.0, 2u);
    const Real r = 5.0 * radiusFor<D>(x.size(), 20.0);
    expectSameList(bruteForce<D>(x, x, r), search<D>(x, x, r, 1.7 * r));
    expectSameList(bruteForce<D>(x, x, 0.3 * r), search<D>(x, x, 0.3 * r, r));
}

TYPED_TEST(NeighbourSearchTest, ClusteredWithFarOutliersMatchesBruteForce)
{
    constexpr int D = TypeParam::value;
    const auto x = clustered<D>(3000, 3u);
    const Real r = 0.004;
    const CellGrid<D> grid(x, r);
    // Uncapped, the outliers would ask for ~(1e9 / 0.004)^D cells.
    const Index cap = std::max(CellGrid<D>::minCells, CellGrid<D>::cellsPerPoint * Index(x.size()));
    EXPECT_LE(grid.cellCount(), cap);
    EXPECT_GT(grid.cellSize(), 2.0 * r); // the fallback to larger cells was taken
    NeighbourList list;
    sph::findNeighbours(grid, x, x, r, list);
    expectSameList(bruteForce<D>(x, x, r), list);
    // The outliers find only themselves.
    for (std::size_t i = x.size() - 3; i < x.size(); ++i) {
        ASSERT_EQ(list.count(i), 1u);
        EXPECT_EQ(list[i][0], std::int32_t(i));
    }
}

TYPED_TEST(NeighbourSearchTest, TargetsDifferentFromSources)
{
    // Fluid in the unit box, a wall of three lattice layers below it in every direction, and
    // targets that lie outside the source bounding box (both directions).
    constexpr int D = TypeParam::value;
    const auto fluid = uniform<D>(1500, 0.0, 1.0, 4u);
    const Real dx = 0.04;
    Points<D> wall;
    const int nx = int(1.0 / dx) + 7;
    const Index total = Index(std::pow(nx, D));
    for (Index k = 0; k < total; ++k) {
        sph::Vec<D> p;
        Index rest = k;
        bool outside = false;
        for (int d = 0; d < D; ++d) {
            p[d] = (Real(rest % nx) - 3.0 + 0.5) * dx;
            rest /= nx;
            outside = outside || p[d] < 0.0 || p[d] > 1.0;
        }
        if (outside) wall.push_back(p);
    }
    const Real r = 2.6 * dx;
    expectSameList(bruteForce<D>(wall, fluid, r), search<D>(wall, fluid, r, r));
    expectSameList(bruteForce<D>(fluid, wall, r), search<D>(fluid, wall, r, r));

    // Fluid targets against a source set confined to a corner: most targets are off the grid.
    const auto corner = uniform<D>(500, 0.9, 1.0, 5u);
    expectSameList(bruteForce<D>(corner, fluid, 0.05), search<D>(corner, fluid, 0.05, 0.05));
    const NeighbourList wallFluid = search<D>(wall, fluid, r, r);
    EXPECT_GT(wallFluid.pairs(), 0u);
    EXPECT_EQ(wallFluid.size(), fluid.size());
}

TYPED_TEST(NeighbourSearchTest, DuplicatePositions)
{
    constexpr int D = TypeParam::value;
    auto x = uniform<D>(400, 0.0, 1.0, 6u);
    const sph::Vec<D> spot = x[17];
    for (int k = 0; k < 6; ++k) x.insert(x.begin() + 3 * k, spot);
    for (int k = 0; k < 4; ++k) x.push_back(x[100]);
    const Real r = radiusFor<D>(x.size(), 10.0);
    const NeighbourList list = sph::findNeighbours<D>(x, r);
    expectSameList(bruteForce<D>(x, x, r), list);

    // All copies of a point see each other.
    std::vector<std::int32_t> copies;
    for (std::size_t j = 0; j < x.size(); ++j)
        if (x[j] == spot) copies.push_back(std::int32_t(j));
    ASSERT_EQ(copies.size(), 7u);
    for (std::int32_t i : copies) {
        const auto row = list[std::size_t(i)];
        for (std::int32_t j : copies) EXPECT_TRUE(std::binary_search(row.begin(), row.end(), j));
    }

    // Every point at one position: one cell, everybody neighbours everybody.
    const Points<D> same(9, sph::Vec<D>::Constant(0.25));
    const NeighbourList all = sph::findNeighbours<D>(same, 0.1);
    EXPECT_EQ(all.pairs(), 81u);
    expectSameList(bruteForce<D>(same, same, 0.1), all);
}

TYPED_TEST(NeighbourSearchTest, SingleParticleFindsItself)
{
    constexpr int D = TypeParam::value;
    const Points<D> x(1, sph::Vec<D>::Constant(-4.5));
    const NeighbourList list = sph::findNeighbours<D>(x, 0.1);
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list.offsets, (std::vector<Index>{0, 1}));
    EXPECT_EQ(list.neighbours, (std::vector<std::int32_t>{0}));
}

TYPED_TEST(NeighbourSearchTest, EmptySets)
{
    constexpr int D = TypeParam::value;
    const Points<D> none;
    const auto some = uniform<D>(5, 0.0, 1.0, 7u);

    const NeighbourList empty = sph::findNeighbours<D>(none, 0.5);
    EXPECT_EQ(empty.size(), 0u);
    EXPECT_EQ(empty.pairs(), 0u);
    EXPECT_EQ(empty.offsets, (std::vector<Index>{0}));

    // Targets without sources: one empty row each.
    const NeighbourList noSources = search<D>(none, some, 0.5, 0.5);
    EXPECT_EQ(noSources.size(), 5u);
    EXPECT_EQ(noSources.offsets, (std::vector<Index>(6, 0)));
    EXPECT_EQ(noSources.pairs(), 0u);

    // Sources without targets; and reusing a list clears what it held.
    NeighbourList out = sph::findNeighbours<D>(some, 2.0);
    EXPECT_EQ(out.pairs(), 25u);
    const CellGrid<D> grid(some, 2.0);
    sph::findNeighbours(grid, some, none, 2.0, out);
    EXPECT_EQ(out.size(), 0u);
    EXPECT_EQ(out.pairs(), 0u);
    EXPECT_EQ(out.offsets, (std::vector<Index>{0}));

    EXPECT_TRUE(sph::cellOrder<D>(none, 0.5).empty());
    sph::ParticleSet<D> set("empty");
    EXPECT_NO_THROW(sph::sortByCell(set, 0.5));
    EXPECT_EQ(set.size(), 0u);
}

TYPED_TEST(NeighbourSearchTest, FarAndNonFiniteTargetsFindNothing)
{
    constexpr int D = TypeParam::value;
    const auto src = uniform<D>(200, 0.0, 1.0, 8u);
    const Real inf = std::numeric_limits<Real>::infinity();
    Points<D> tgt{sph::Vec<D>::Constant(1.0e300), sph::Vec<D>::Constant(-1.0e300),
                  sph::Vec<D>::Constant(inf), sph::Vec<D>::Constant(std::nan("")),
                  sph::Vec<D>::Constant(1.5), src[3]};
    const NeighbourList list = search<D>(src, tgt, 0.3, 0.3);
    expectSameList(bruteForce<D>(src, tgt, 0.3), list);
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(list.count(i), 0u) << i;
    EXPECT_GE(list.count(5), 1u);
}

TYPED_TEST(NeighbourSearchTest, ResultIndependentOfThreadCount)
{
#if defined(_OPENMP)
    constexpr int D = TypeParam::value;
    auto x = clustered<D>(4000, 9u);
    const auto more = uniform<D>(4000, 0.0, 1.0, 10u);
    x.insert(x.end(), more.begin(), more.end());
    const Real r = 0.01;
    const int previous = omp_get_max_threads();
    omp_set_num_threads(1);
    const NeighbourList one = sph::findNeighbours<D>(x, r);
    omp_set_num_threads(2);
    int used = 0;
#pragma omp parallel
    {
#pragma omp single
        used = omp_get_num_threads();
    }
    const NeighbourList two = sph::findNeighbours<D>(x, r);
    omp_set_num_threads(previous);
    EXPECT_EQ(used, 2);
    EXPECT_EQ(one.offsets, two.offsets);
    EXPECT_EQ(one.neighbours, two.neighbours);
    expectSameList(bruteForce<D>(x, x, r), two);
#else
    GTEST_SKIP() << "built without OpenMP";
#endif
}

TYPED_TEST(NeighbourSearchTest, CellOrderIsAStableSortByCell)
{
    constexpr int D = TypeParam::value;
    const auto x = uniform<D>(3000, -1.0, 1.0, 11u);
    const Real cellSize = 0.3; // many points per cell, so stability is tested
    const auto order = sph::cellOrder<D>(x, cellSize);
    ASSERT_EQ(order.size(), x.size());
    std::vector<std::size_t> sorted(order);
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);

    const CellGrid<D> grid(x, cellSize);
    bool moved = false;
    for (std::size_t i = 1; i < order.size(); ++i) {
        const Index a = grid.cellOf(x[order[i - 1]]);
        const Index b = grid.cellOf(x[order[i]]);
        ASSERT_LE(a, b) << i;
        if (a == b) {
            ASSERT_LT(order[i - 1], order[i]) << i;
        }
        moved = moved || order[i] != i;
    }
    EXPECT_TRUE(moved);
    // Row-major: the last coordinate varies fastest between consecutive cells.
    if (D > 1) {
        typename CellGrid<D>::Coords c{};
        const Index k0 = grid.cellIndex(c);
        c[D - 1] = 1;
        EXPECT_EQ(grid.cellIndex(c), k0 + 1);
    }
}

TYPED_TEST(NeighbourSearchTest, SortByCellKeepsFieldsAndNeighbourhoods)
{
    constexpr int D = TypeParam::value;
    using V = sph::Vec<D>;
    sph::ParticleSet<D> set("fluid");
    const auto x0 = uniform<D>(2500, 0.0, 1.0, 12u);
    set.resize(x0.size());
    auto field = [](const V& p) { return 3.0 * p.sum() + 1.0; };
    for (std::size_t i = 0; i < set.size(); ++i) {
        set.position[i] = x0[i];
        set.velocity[i] = 2.0 * x0[i] + V::Ones();
        set.mass[i] = field(x0[i]);
        set.density[i] = 1000.0 + Real(i);
        set.h[i] = x0[i][0];
    }
    auto& colour = set.scalar("colour");
    auto& normal = set.vector("normal");
    auto& tag = set.integer("tag");
    for (std::size_t i = 0; i < set.size(); ++i) {
        colour[i] = -field(x0[i]);
        normal[i] = -x0[i];
        tag[i] = int(i % 7);
    }
    const Real r = radiusFor<D>(x0.size(), 15.0);

    // Neighbourhoods by id, before.
    auto byId = [](const sph::ParticleSet<D>& s, const NeighbourList& l) {
        std::map<Index, std::set<Index>> m;
        for (std::size_t i = 0; i < l.size(); ++i)
            for (std::int32_t j : l[i]) m[s.id[i]].insert(s.id[std::size_t(j)]);
        return m;
    };
    const auto before = byId(set, sph::findNeighbours<D>(set.position, r));

    sph::sortByCell(set, r);

    ASSERT_EQ(set.size(), x0.size());
    std::vector<bool> seen(x0.size(), false);
    bool moved = false;
    for (std::size_t i = 0; i < set.size(); ++i) {
        const std::size_t k = std::size_t(set.id[i]);
        ASSERT_LT(k, x0.size());
        EXPECT_FALSE(seen[k]) << "id " << k << " twice";
        seen[k] = true;
        moved = moved || k != i;
        EXPECT_EQ(set.position[i], x0[k]) << i;
        EXPECT_EQ(set.velocity[i], 2.0 * x0[k] + V::Ones()) << i;
        EXPECT_EQ(set.mass[i], field(x0[k])) << i;
        EXPECT_EQ(set.density[i], 1000.0 + Real(k)) << i;
        EXPECT_EQ(set.h[i], x0[k][0]) << i;
        EXPECT_EQ(set.scalar("colour")[i], -field(x0[k])) << i;
        EXPECT_EQ(set.vector("normal")[i], -x0[k]) << i;
        EXPECT_EQ(set.integer("tag")[i], int(k % 7)) << i;
    }
    EXPECT_TRUE(moved);

    // Sorted by cell now; neighbourhoods by id unchanged.
    const CellGrid<D> grid(set.position, r);
    for (std::size_t i = 1; i < set.size(); ++i)
        ASSERT_LE(grid.cellOf(set.position[i - 1]), grid.cellOf(set.position[i])) << i;
    const NeighbourList after = sph::findNeighbours<D>(set.position, r);
    EXPECT_EQ(before, byId(set, after));
    expectSameList(bruteForce<D>(set.position, set.position, r), after);
}

// Pairs at exactly the radius are excluded (kernels vanish there); just inside is included.
TEST(NeighbourSearch, DistanceEqualToRadiusIsExcluded)
{
    const Points<1> x1{sph::Vec<1>(0.0), sph::Vec<1>(0.5), sph::Vec<1>(1.0), sph::Vec<1>(1.5),
                       sph::Vec<1>(2.5)};
    const NeighbourList l1 = sph::findNeighbours<1>(x1, 1.0);
    EXPECT_EQ(l1.offsets, (std::vector<Index>{0, 2, 5, 8, 10, 11}));
    EXPECT_EQ(l1.neighbours, (std::vector<std::int32_t>{0, 1, 0, 1, 2, 1, 2, 3, 2, 3, 4}));

    const Points<2> x2{sph::Vec<2>(0.0, 0.0), sph::Vec<2>(3.0, 4.0)};
    EXPECT_EQ(sph::findNeighbours<2>(x2, 5.0).pairs(), 2u);
    EXPECT_EQ(sph::findNeighbours<2>(x2, std::nextafter(5.0, 6.0)).pairs(), 4u);

    const Points<3> x3{sph::Vec<3>(1.0, 1.0, 1.0), sph::Vec<3>(3.0, 4.0, 7.0)};
    EXPECT_EQ(sph::findNeighbours<3>(x3, 7.0).pairs(), 2u);
    EXPECT_EQ(sph::findNeighbours<3>(x3, std::nextafter(7.0, 8.0)).pairs(), 4u);

    // On a lattice with radius = spacing, only the point itself remains.
    Points<2> lattice;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) lattice.emplace_back(0.25 * i, 0.25 * j);
    const NeighbourList ll = sph::findNeighbours<2>(lattice, 0.25);
    EXPECT_EQ(ll.pairs(), lattice.size());
    const NeighbourList ll2 = sph::findNeighbours<2>(lattice, 0.3);
    expectSameList(bruteForce<2>(lattice, lattice, 0.3), ll2);
    EXPECT_EQ(ll2.count(55), 5u);
}

TEST(NeighbourSearch, ListAccessorsAgree)
{
    const auto x = uniform<2>(500, 0.0, 1.0, 13u);
    const NeighbourList l = sph::findNeighbours<2>(x, 0.08);
    ASSERT_EQ(l.size(), x.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < l.size(); ++i) {
        const auto row = l[i];
        EXPECT_EQ(row.size(), l.count(i));
        EXPECT_EQ(row.begin(), l.begin(i));
        EXPECT_EQ(row.end(), l.end(i));
        EXPECT_EQ(row.begin(), l.neighbours.data() + l.offsets[i]);
        total += row.size();
    }
    EXPECT_EQ(total, l.pairs());
    EXPECT_EQ(Index(l.pairs()), l.offsets.back());
}

TEST(NeighbourSearch, GridPointsArePartitionedByCell)
{
    const auto x = uniform<3>(1000, -1.0, 2.0, 14u);
    const CellGrid<3> grid(x, 0.4);
    EXPECT_GE(grid.cellSize(), 0.4);
    const auto& start = grid.cellStart();
    ASSERT_EQ(Index(start.size()), grid.cellCount() + 1);
    EXPECT_EQ(grid.cellCount(), grid.dims()[0] * grid.dims()[1] * grid.dims()[2]);
    EXPECT_EQ(start.front(), 0);
    EXPECT_EQ(start.back(), Index(x.size()));
    for (Index c = 0; c < grid.cellCount(); ++c)
        for (Index k = start[c]; k < start[c + 1]; ++k) {
            EXPECT_EQ(grid.cellOf(x[grid.points()[k]]), c);
            if (k > start[c]) {
                EXPECT_LT(grid.points()[k - 1], grid.points()[k]);
            }
        }
}

TEST(NeighbourSearch, InvalidInputIsAnError)
{
    const auto x = uniform<2>(50, 0.0, 1.0, 15u);
    EXPECT_THROW(CellGrid<2>(x, 0.0), sph::Error);
    EXPECT_THROW(CellGrid<2>(x, -1.0), sph::Error);
    EXPECT_THROW(CellGrid<2>(x, std::numeric_limits<Real>::infinity()), sph::Error);
    auto bad = x;
    bad[7][1] = std::nan("");
    EXPECT_THROW(CellGrid<2>(bad, 0.1), sph::Error);

    const CellGrid<2> grid(x, 0.1);
    NeighbourList out;
    EXPECT_THROW(sph::findNeighbours(grid, x, x, 0.2, out), sph::Error); // radius > cell size
    EXPECT_THROW(sph::findNeighbours(grid, x, x, 0.0, out), sph::Error);
    const Points<2> fewer(x.begin(), x.begin() + 10);
    EXPECT_THROW(sph::findNeighbours(grid, fewer, x, 0.1, out), sph::Error); // stale grid
    EXPECT_NO_THROW(sph::findNeighbours(grid, x, fewer, 0.1, out));
}

} // namespace
