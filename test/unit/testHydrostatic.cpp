// A water column at rest in a tank (the dam break without the dam break): after 0.5 s the
// interior pressure must stay within 2% of rho0 g (H - y) and no particle may cross a wall, for
// plain SPH and for the corrected schemes. Runs the real solver core on a small case. And the
// solver's state is the same to the bit on one thread and on two, whose split of every loop
// moves with the threads' timings (ThreadBalance).
#include "sph/case/Case.hpp"
#include "sph/core/ThreadAdapter.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>

#include <unistd.h>

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace sph;
namespace fs = std::filesystem;

namespace {

const char* const deltaSph = "densityDiffusion { type deltaSPH; delta 0.1; }\nartificialViscosity { alpha 0.02; }\n";
const char* const riemann = "densityDiffusion { type riemann; }\nartificialViscosity { type riemann; }\n";

fs::path writeCase(const std::string& correction, double dx = 0.025, const std::string& dissipation = deltaSph)
{
    const std::string tag = dissipation == deltaSph ? "" : "Riemann";
    const fs::path dir = fs::temp_directory_path() / ("sphHydrostatic" + correction + tag + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict") << "endTime 0.5; writeInterval 0.5;\n";
    std::ofstream(dir / "system" / "sphSchemes")
        << "kernel { type cubicSpline; hOverDx 1.3; }\n"
        << "correction { type " << correction << "; }\n"
        << dissipation;
    std::ofstream(dir / "system" / "particleDict")
        << "dimension 2; dx " << dx << ";\n"
        << "fluid { blocks ( { min (0 0); max (0.5 0.5); } ); pressure hydrostatic; freeSurface 0.5; }\n"
        << "walls ( { type box; min (0 0); max (0.5 0.8); layers 3; open (top); } );\n";
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0.001; equationOfState { type tait; c0 31.3; gamma 7; }\n";
    return dir;
}

// The case's column, generated and run by the solver core (no time loop, no output) to endTime;
// beforeStep, if given, runs before every step.
FluidSystem<2> runColumn(const fs::path& dir, Real endTime, const std::function<void()>& beforeStep = {})
{
    Case c(dir);
    FluidSystem<2> s;
    s.gravity = Vec<2>(0.0, -9.81);
    generateParticles<2>(c.dict("system/particleDict"), c.dict("constant/physicalProperties"), s);
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    while (s.time < endTime) {
        if (beforeStep) beforeStep();
        solver.step(std::min(solver.stableStep().dt, endTime - s.time + 1e-15));
    }
    return s;
}

// Two runs of the column in the same state to the bit.
void expectSameBits(const FluidSystem<2>& one, const FluidSystem<2>& two)
{
    ASSERT_EQ(one.step, two.step);
    EXPECT_EQ(one.time, two.time);
    for (std::size_t i = 0; i < one.fluid.size(); ++i) {
        ASSERT_EQ(one.fluid.position[i], two.fluid.position[i]) << "particle " << i;
        ASSERT_EQ(one.fluid.velocity[i], two.fluid.velocity[i]) << "particle " << i;
        ASSERT_EQ(one.fluid.density[i], two.fluid.density[i]) << "particle " << i;
    }
}

// The column at rest after 0.5 s (about 3 acoustic crossings): hydrostatic pressure within 2%
// in the interior, no particle through a wall, no motion.
void expectColumnAtRest(const fs::path& dir)
{
    const FluidSystem<2> s = runColumn(dir, 0.5);

    const Real rho0 = 1000.0, g = 9.81, H = 0.5, dx = 0.025;
    std::size_t interior = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const Vec<2> x = s.fluid.position[i];
        // No particle inside or beyond the walls (their first layer is dx/2 outside the faces).
        EXPECT_GT(x[0], 0.0) << "particle " << s.fluid.id[i] << " crossed the left wall";
        EXPECT_LT(x[0], 0.5) << "particle " << s.fluid.id[i] << " crossed the right wall";
        EXPECT_GT(x[1], 0.0) << "particle " << s.fluid.id[i] << " crossed the bottom";
        // Interior: away from the free surface, where the kernel support is full.
        if (x[1] < H - 3 * dx && x[1] > 2 * dx) {
            ++interior;
            const Real expected = rho0 * g * (H - x[1]);
            EXPECT_NEAR(s.fluid.pressure[i], expected, 0.02 * expected)
                << "particle " << s.fluid.id[i] << " at y = " << x[1];
        }
        EXPECT_LT(s.fluid.velocity[i].norm(), 0.05) << "particle " << s.fluid.id[i] << " is not at rest";
    }
    EXPECT_GT(interior, 200u);
    fs::remove_all(dir);
}

class Hydrostatic : public ::testing::TestWithParam<std::string> {};

} // namespace

TEST_P(Hydrostatic, PressureStaysHydrostaticAndNoParticleCrossesAWall)
{
    expectColumnAtRest(writeCase(GetParam()));
}

// The Riemann dissipation's pressure diffusion sees the walls' extrapolated (hydrostatic)
// pressure, so a column at rest has nothing to diffuse next to the floor either.
TEST_P(Hydrostatic, HoldsWithTheRiemannDissipation)
{
    expectColumnAtRest(writeCase(GetParam(), 0.025, riemann));
}

INSTANTIATE_TEST_SUITE_P(Corrections, Hydrostatic, ::testing::Values("none", "fpm", "kgf"));

// 2500 fluid particles (above the OpenMP threshold), 0.03 s: a few hundred steps, and the
// balanced loops re-split every step from the threads' timings.
TEST(HydrostaticThreads, SameBitsOnOneThreadAndOnTwo)
{
#if defined(_OPENMP)
    const fs::path dir = writeCase("fpm", 0.01);
    auto run = [&](int threads) {
        omp_set_num_threads(threads);
        return runColumn(dir, 0.03);
    };
    const int previous = omp_get_max_threads();
    const FluidSystem<2> one = run(1), two = run(2);
    omp_set_num_threads(previous);
    ASSERT_GT(one.fluid.size(), 2000u);
    EXPECT_GT(one.step, 100);
    expectSameBits(one, two);
    fs::remove_all(dir);
#else
    GTEST_SKIP() << "built without OpenMP";
#endif
}

// The run loop changes the thread count between steps when the cores are shared
// (ThreadAdapter): here forced to, every few steps, 2 -> 1 -> 2 ...; the state must be the
// 1-thread run's to the bit.
TEST(HydrostaticThreads, SameBitsWhenTheThreadCountChangesBetweenSteps)
{
#if defined(_OPENMP)
    const fs::path dir = writeCase("fpm", 0.01);
    const int previous = omp_get_max_threads();
    omp_set_num_threads(1);
    const FluidSystem<2> one = runColumn(dir, 0.03);
    omp_set_num_threads(2);
    ThreadAdapter::Settings fast;
    fast.window = 3;
    fast.period = 3;
    fast.shareThreshold = 2.0; // always "shared"
    fast.gain = 100.0;         // and always worth switching
    ThreadAdapter threads(2, true, fast);
    int changes = 0;
    bool first = true;
    const FluidSystem<2> s = runColumn(dir, 0.03, [&] {
        if (!first) changes += !threads.record(1e-3, 1e-3).empty(); // after the previous step
        first = false;
        threads.apply();
    });
    omp_set_num_threads(previous);
    EXPECT_GT(changes, 10);
    expectSameBits(one, s);
    fs::remove_all(dir);
#else
    GTEST_SKIP() << "built without OpenMP";
#endif
}
