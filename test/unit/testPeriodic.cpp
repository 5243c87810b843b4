// Periodic boundaries (sph/particles/Periodicity.hpp):
//  - the neighbour search across periodic axes equals brute force with minimum-image distances,
//    in 1D, 2D and 3D, with some or all axes periodic, with periods of fewer than three cells,
//    and with positions up to a fraction of a period outside the box;
//  - minimum image and wrap;
//  - the flow solver: a periodic lattice has the same kernel sum at every particle (no boundary
//    anywhere), and translating a disordered periodic set by any distance (wrapped or not) gives
//    the same rates to round-off; positions stay inside the box;
//  - system/particleDict: a block filling the period is seamless (every particle dx from its
//    nearest neighbour, across the boundary too), and bad input (an extent that is not a whole
//    number of dx, walls on a periodic axis, an unknown axis, a missing domain, a misaligned block).
#include "sph/case/Case.hpp"
#include "sph/core/Error.hpp"
#include "sph/particles/NeighbourList.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/particles/Periodicity.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <type_traits>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

template <int D>
using Points = std::vector<Vec<D>>;

template <int D>
NeighbourList bruteForce(const Points<D>& src, const Points<D>& tgt, Real radius, const Periodicity<D>& per)
{
    NeighbourList out;
    out.offsets.push_back(0);
    for (const auto& x : tgt) {
        for (std::size_t j = 0; j < src.size(); ++j) {
            if (per.minimumImage(src[j] - x).squaredNorm() < radius * radius) out.neighbours.push_back(std::int32_t(j));
        }
        out.offsets.push_back(Index(out.neighbours.size()));
    }
    return out;
}

template <int D>
Periodicity<D> box(std::array<bool, D> axes, Real lo, Real L)
{
    Periodicity<D> p;
    p.periodic = axes;
    p.min = Vec<D>::Constant(lo);
    p.length = Vec<D>::Constant(L);
    return p;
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

template <int D>
void expectMatchesBruteForce(const Points<D>& x, Real radius, Real cellSize, const Periodicity<D>& per)
{
    const CellGrid<D> grid(x, cellSize, per);
    NeighbourList list;
    findNeighbours(grid, x, x, radius, list);
    const NeighbourList ref = bruteForce<D>(x, x, radius, per);
    ASSERT_EQ(ref.offsets, list.offsets);
    ASSERT_EQ(ref.neighbours, list.neighbours);
}

template <class DimType>
class PeriodicSearchTest : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<int, 1>, std::integral_constant<int, 2>,
                              std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(PeriodicSearchTest, Dims);

TYPED_TEST(PeriodicSearchTest, AllAxesPeriodicMatchBruteForceWithMinimumImage)
{
    constexpr int D = TypeParam::value;
    std::array<bool, D> all;
    all.fill(true);
    const auto per = box<D>(all, -0.5, 2.0);
    const auto x = uniform<D>(D == 3 ? 3000 : 1500, -0.5, 1.5, 11);
    const Real r = D == 1 ? 0.01 : D == 2 ? 0.08 : 0.2;
    expectMatchesBruteForce<D>(x, r, r, per);
    // Cells wider than the radius, and periods of two and one cells (scanned whole).
    expectMatchesBruteForce<D>(x, r, 2.3 * r, per);
    expectMatchesBruteForce<D>(x, 0.9, 0.9, per);
    expectMatchesBruteForce<D>(x, 0.6, 1.0, per);
    // Pairs across the boundary exist (the test can fail): more pairs than without periodicity.
    const CellGrid<D> open(x, r);
    NeighbourList plain;
    findNeighbours(open, x, x, r, plain);
    const CellGrid<D> grid(x, r, per);
    NeighbourList wrapped;
    findNeighbours(grid, x, x, r, wrapped);
    EXPECT_GT(wrapped.pairs(), plain.pairs());
}

TYPED_TEST(PeriodicSearchTest, SomeAxesPeriodicAndPositionsOutsideTheBox)
{
    constexpr int D = TypeParam::value;
    std::array<bool, D> first{};
    first[0] = true; // only x periodic; the others are open
    const auto per = box<D>(first, 0.0, 1.0);
    auto x = uniform<D>(1200, 0.0, 1.0, 5);
    // Drifted particles: up to 5% of the period outside the box, on both sides.
    for (std::size_t i = 0; i < x.size(); i += 7) x[i][0] += (i % 2 ? 0.05 : -0.05);
    const Real r = D == 1 ? 0.01 : D == 2 ? 0.07 : 0.15;
    expectMatchesBruteForce<D>(x, r, r, per);
}

TYPED_TEST(PeriodicSearchTest, PeriodShorterThanTwoRadiiIsAnError)
{
    constexpr int D = TypeParam::value;
    std::array<bool, D> all;
    all.fill(true);
    const auto per = box<D>(all, 0.0, 1.0);
    const auto x = uniform<D>(50, 0.0, 1.0, 3);
    EXPECT_THROW(CellGrid<D>(x, 0.51, per), Error);
    EXPECT_NO_THROW(CellGrid<D>(x, 0.5, per));
}

TEST(Periodicity, MinimumImageAndWrap)
{
    Periodicity<2> p = box<2>({true, false}, -1.0, 2.0);
    EXPECT_EQ(p.minimumImage(Vec<2>(1.5, 1.5)), Vec<2>(-0.5, 1.5));
    EXPECT_EQ(p.minimumImage(Vec<2>(-1.25, -1.5)), Vec<2>(0.75, -1.5));
    EXPECT_EQ(p.minimumImage(Vec<2>(0.25, 3.0)), Vec<2>(0.25, 3.0));
    EXPECT_EQ(p.wrap(Vec<2>(1.5, 7.0)), Vec<2>(-0.5, 7.0));
    EXPECT_EQ(p.wrap(Vec<2>(-1.5, 7.0)), Vec<2>(0.5, 7.0));
    EXPECT_EQ(p.wrap(Vec<2>(1.0, 0.0)), Vec<2>(-1.0, 0.0)); // the far face belongs to the near one
    EXPECT_EQ(p.wrap(Vec<2>(0.3, 0.0)), Vec<2>(0.3, 0.0));  // inside: untouched, bit for bit
    const Vec<2> w = p.wrap(Vec<2>(-1.0 - 1e-17, 0.0));     // rounds onto the far face
    EXPECT_GE(w[0], -1.0);
    EXPECT_LT(w[0], 1.0);
}

// ---- the flow solver ------------------------------------------------------------------------

fs::path writeCase(const std::string& name, const std::string& schemes)
{
    const fs::path dir = fs::temp_directory_path() / ("sphPeriodic" + name + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict") << "endTime 1; writeInterval 1;\n";
    std::ofstream(dir / "system" / "sphSchemes") << "kernel { type wendlandC2; hOverDx 1.3; }\n" << schemes;
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0.01; equationOfState { type tait; c0 10; gamma 7; backgroundPressure 1000; }\n";
    return dir;
}

// An n x n periodic unit square (dx = 1/n), positions jittered by `jitter` dx, a smooth velocity
// and density field.
FluidSystem<2> periodicSquare(int n, Real jitter)
{
    FluidSystem<2> s;
    const Real dx = 1.0 / n;
    s.dx = dx;
    s.periodic = box<2>({true, true}, 0.0, 1.0);
    s.fluid.resize(std::size_t(n * n));
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<Real> u(-1.0, 1.0);
    const Real pi = std::acos(-1.0);
    for (int k = 0; k < n * n; ++k) {
        const std::size_t i = std::size_t(k);
        Vec<2> x((k % n + 0.5 + jitter * u(rng)) * dx, (k / n + 0.5 + jitter * u(rng)) * dx);
        s.fluid.position[i] = s.periodic.wrap(x);
        const Vec<2>& y = s.fluid.position[i];
        s.fluid.velocity[i] = Vec<2>(std::sin(2 * pi * y[0]) * std::cos(2 * pi * y[1]),
                                     -std::cos(2 * pi * y[0]) * std::sin(2 * pi * y[1]));
        s.fluid.density[i] = 1000.0 * (1.0 + 0.002 * std::cos(2 * pi * y[0]));
        s.fluid.mass[i] = 1000.0 * dx * dx;
        s.fluid.id[i] = k;
    }
    return s;
}

const std::string allTerms = "correction { type kgf; }\ncorrectedForm reverse;\n"
                             "correctedTerms (pressureGradient divergence densityGradient);\n"
                             "densityDiffusion { type deltaSPH; delta 0.1; }\n";

TEST(PeriodicSolver, LatticeHasFullSupportEverywhere)
{
    const fs::path dir = writeCase("Lattice", "correction { type none; }\n");
    Case c(dir);
    FluidSystem<2> s = periodicSquare(20, 0.0);
    for (auto& v : s.fluid.velocity) v.setZero();
    for (auto& r : s.fluid.density) r = 1000.0;
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    const auto& sum = s.fluid.scalar("kernelSum");
    const auto& nb = s.fluid.integer("neighbours");
    const auto& a = s.fluid.vector("acceleration");
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        EXPECT_NEAR(sum[i], sum[0], 1e-13) << "particle " << i;
        EXPECT_EQ(nb[i], nb[0]) << "particle " << i;
        // Uniform pressure on a lattice without a boundary: no force.
        EXPECT_LT(a[i].norm(), 1e-11) << "particle " << i;
    }
    fs::remove_all(dir);
}

// Rates of the disordered square, and of the same square translated by `shift` (then wrapped or
// left outside the box), matched by particle id.
void expectTranslationInvariant(const std::string& schemes, const Vec<2>& shift, bool wrapAfter)
{
    const fs::path dir = writeCase("Shift", schemes);
    Case c(dir);
    FluidSystem<2> a = periodicSquare(24, 0.2);
    FluidSystem<2> b = a;
    for (auto& x : b.fluid.position) {
        x += shift;
        if (wrapAfter) x = b.periodic.wrap(x);
    }
    WcsphSolver<2> sa(c, a), sb(c, b);
    sa.initialise(false);
    sb.initialise(false);
    const auto& accA = a.fluid.vector("acceleration");
    const auto& accB = b.fluid.vector("acceleration");
    const auto& rateA = a.fluid.scalar("densityRate");
    const auto& rateB = b.fluid.scalar("densityRate");
    Real aScale = 0, rScale = 0;
    for (std::size_t i = 0; i < a.fluid.size(); ++i) {
        aScale = std::max(aScale, accA[i].norm());
        rScale = std::max(rScale, std::abs(rateA[i]));
    }
    ASSERT_GT(aScale, 1.0);
    ASSERT_GT(rScale, 1.0);
    // The solver sorts particles by cell: match them by id.
    std::vector<std::size_t> where(b.fluid.size());
    for (std::size_t i = 0; i < b.fluid.size(); ++i) where[std::size_t(b.fluid.id[i])] = i;
    for (std::size_t i = 0; i < a.fluid.size(); ++i) {
        const std::size_t j = where[std::size_t(a.fluid.id[i])];
        ASSERT_LT((accA[i] - accB[j]).norm(), 1e-11 * aScale) << "particle id " << a.fluid.id[i];
        ASSERT_LT(std::abs(rateA[i] - rateB[j]), 1e-11 * rScale) << "particle id " << a.fluid.id[i];
    }
    fs::remove_all(dir);
}

TEST(PeriodicSolver, ShiftedByOnePeriodGivesIdenticalRates)
{
    expectTranslationInvariant("correction { type none; }\n", Vec<2>(1.0, 0.0), false);
    expectTranslationInvariant(allTerms, Vec<2>(0.0, -1.0), false);
}

TEST(PeriodicSolver, AnyTranslationAcrossTheBoundaryGivesTheSameRates)
{
    expectTranslationInvariant("correction { type none; }\n", Vec<2>(0.37, 0.81), true);
    expectTranslationInvariant(allTerms, Vec<2>(0.37, 0.81), true);
    expectTranslationInvariant(allTerms + "shifting { type deltaPlus; }\n", Vec<2>(-0.5, 0.25), true);
}

TEST(PeriodicSolver, PositionsStayInTheBox)
{
    const fs::path dir = writeCase("Steps", allTerms + "shifting { type deltaPlus; }\n");
    Case c(dir);
    FluidSystem<2> s = periodicSquare(16, 0.1);
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    for (int k = 0; k < 200; ++k) solver.step(solver.stableStep().dt);
    for (const auto& x : s.fluid.position) {
        for (int d = 0; d < 2; ++d) {
            ASSERT_GE(x[d], 0.0);
            ASSERT_LT(x[d], 1.0);
        }
    }
    fs::remove_all(dir);
}

// ---- system/particleDict ----------------------------------------------------------------------

const char* properties = "rho0 1000; equationOfState { type tait; c0 10; gamma 7; }\n";

FluidSystem<2> generate(const std::string& particleDict)
{
    FluidSystem<2> s;
    generateParticles<2>(Dictionary::parse(particleDict, "system/particleDict"),
                         Dictionary::parse(properties, "constant/physicalProperties"), s);
    return s;
}

std::string errorOf(const std::string& particleDict)
{
    try {
        generate(particleDict);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(PeriodicGenerator, BlockFillingThePeriodIsSeamless)
{
    const FluidSystem<2> s = generate("dimension 2;\ndx 0.1;\nperiodic (x y);\n"
                                      "domain { min (0 0); max (1 1); }\n"
                                      "fluid { blocks ( { min (0 0); max (1 1); } ); }\n");
    ASSERT_EQ(s.fluid.size(), 100u);
    EXPECT_TRUE(s.periodic.periodic[0] && s.periodic.periodic[1]);
    EXPECT_EQ(s.periodic.length, Vec<2>(1.0, 1.0));
    // Every particle has its four nearest neighbours at exactly dx, through the boundary too.
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        int near = 0;
        for (std::size_t j = 0; j < s.fluid.size(); ++j) {
            const Real d = s.periodic.minimumImage(s.fluid.position[j] - s.fluid.position[i]).norm();
            if (j != i) EXPECT_GT(d, 0.1 - 1e-12);
            near += std::abs(d - 0.1) < 1e-12;
        }
        EXPECT_EQ(near, 4) << "particle " << i;
    }
}

TEST(PeriodicGenerator, RegionAcrossTheBoundaryWraps)
{
    // A block from 0.5 to 1.5 in a period [0, 1): the half outside lands at 0 to 0.5.
    const FluidSystem<2> s = generate("dimension 2;\ndx 0.1;\nperiodic (x);\n"
                                      "domain { min (0 0); max (1 1); }\n"
                                      "fluid { blocks ( { min (0.5 0); max (1.5 0.3); } ); }\n");
    ASSERT_EQ(s.fluid.size(), 30u);
    for (const auto& x : s.fluid.position) {
        EXPECT_GE(x[0], 0.0);
        EXPECT_LT(x[0], 1.0);
    }
}

TEST(PeriodicGenerator, BadInputNamesFileLineAndEntry)
{
    const std::string notWhole = errorOf("dimension 2;\ndx 0.03;\nperiodic (x);\n"
                                         "domain { min (0 0); max (1 1); }\n"
                                         "fluid { blocks ( { min (0 0); max (0.9 0.9); } ); }\n");
    EXPECT_NE(notWhole.find("not a whole number"), std::string::npos) << notWhole;
    EXPECT_NE(notWhole.find("system/particleDict line 4"), std::string::npos) << notWhole;
    EXPECT_NE(notWhole.find("domain/max"), std::string::npos) << notWhole;

    const std::string walls = errorOf("dimension 2;\ndx 0.1;\nperiodic (x);\n"
                                      "domain { min (0 0); max (1 1); }\n"
                                      "fluid { blocks ( { min (0 0); max (1 0.5); } ); }\n"
                                      "walls ( { type box; min (0 0); max (1 1); layers 3; open (top); } );\n");
    EXPECT_NE(walls.find("Walls on the periodic axis x"), std::string::npos) << walls;
    EXPECT_NE(walls.find("line 6"), std::string::npos) << walls;
    EXPECT_NE(walls.find("open (left right)"), std::string::npos) << walls;
    // Open along the periodic axis: a channel, accepted.
    EXPECT_EQ(errorOf("dimension 2;\ndx 0.1;\nperiodic (x);\n"
                      "domain { min (0 0); max (1 1); }\n"
                      "fluid { blocks ( { min (0 0); max (1 0.5); } ); }\n"
                      "walls ( { type box; min (0 0); max (1 1); layers 3; open (left right top); } );\n"),
              "");

    const std::string axis = errorOf("dimension 2;\ndx 0.1;\nperiodic (x w);\n"
                                     "domain { min (0 0); max (1 1); }\n"
                                     "fluid { blocks ( { min (0 0); max (1 1); } ); }\n");
    EXPECT_NE(axis.find("Unknown periodic axis 'w'"), std::string::npos) << axis;
    EXPECT_NE(axis.find("line 3"), std::string::npos) << axis;
    EXPECT_NE(axis.find("x y"), std::string::npos) << axis;

    const std::string noDomain = errorOf("dimension 2;\ndx 0.1;\nperiodic (y);\n"
                                         "fluid { blocks ( { min (0 0); max (1 1); } ); }\n");
    EXPECT_NE(noDomain.find("needs the domain"), std::string::npos) << noDomain;

    // Two blocks whose lattices are 0.03 apart: fine inside the box (0.13 apart), but 0.07 apart
    // across the boundary.
    const std::string blocks = "fluid { blocks ( { min (0 0); max (0.5 0.5); } { min (0.53 0); max (1.0 0.5); } ); }\n";
    const std::string misaligned = errorOf("dimension 2;\ndx 0.1;\nperiodic (x);\n"
                                           "domain { min (0 0); max (1 1); }\n" + blocks);
    EXPECT_NE(misaligned.find("closer than dx"), std::string::npos) << misaligned;
    EXPECT_EQ(errorOf("dimension 2;\ndx 0.1;\n" + blocks), "");
}

} // namespace
