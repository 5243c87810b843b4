// The dissipation of a linearised Riemann solver (Zhang, Hu & Adams 2017):
// `artificialViscosity { type riemann; eta 3; }` and `densityDiffusion { type riemann; }`.
//  - momentum: no force between separating pairs; below the cap (eta dU < c0) the force is
//    quadratic in the velocities (the low-dissipation limiter); it conserves momentum and
//    removes kinetic energy in one evaluation;
//  - continuity: nothing to diffuse at uniform pressure; a pressure peak is lowered and its
//    neighbours raised;
//  - bad input: delta with type riemann, a corrected density gradient with it, an unknown type,
//    eta <= 0.
// (Momentum over 1000 steps with the corrected forms: testCorrectedForms.cpp; the hydrostatic
// column: testHydrostatic.cpp.)
#include "sph/case/Case.hpp"
#include "sph/core/Error.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

const Real rho0 = 1000.0, dx = 0.01;
const int n = 12; // particles a side

fs::path writeCase(const std::string& name, const std::string& schemes)
{
    const fs::path dir = fs::temp_directory_path() / ("sphRiemann" + name + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict") << "endTime 1; writeInterval 1;\n";
    std::ofstream(dir / "system" / "sphSchemes")
        << "kernel { type cubicSpline; hOverDx 1.3; }\ncorrection { type none; }\n" << schemes;
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0; equationOfState { type tait; c0 20; gamma 7; }\n";
    return dir;
}

// A free n x n block (no walls, no gravity), positions displaced by a smooth deterministic
// pattern of 0.15 dx, velocities from `velocity(x)`, densities from `density(k)`.
FluidSystem<2> block(const std::function<Vec<2>(const Vec<2>&)>& velocity,
                     const std::function<Real(int)>& density = [](int) { return rho0; })
{
    FluidSystem<2> s;
    s.dx = dx;
    s.fluid.resize(std::size_t(n * n));
    for (int k = 0; k < n * n; ++k) {
        const std::size_t i = std::size_t(k);
        const Real a = k % n + 0.5, b = k / n + 0.5;
        const Vec<2> x((a + 0.15 * std::sin(2.3 * a + 1.7 * b)) * dx, (b + 0.15 * std::cos(1.9 * a - 2.9 * b)) * dx);
        s.fluid.position[i] = x;
        s.fluid.velocity[i] = velocity(x);
        s.fluid.density[i] = density(k);
        s.fluid.mass[i] = rho0 * dx * dx;
        s.fluid.id[i] = k;
    }
    return s;
}

// Velocities with approaching and separating pairs, up to about 0.5 m/s.
Vec<2> swirl(const Vec<2>& x)
{
    return Vec<2>(0.5 * std::sin(40.0 * x[1] + 0.3), 0.4 * std::cos(55.0 * x[0] - 0.2 * x[1] * 100.0));
}

// The block's rates after initialise: the fields `acceleration` and `densityRate`.
FluidSystem<2> rates(const std::string& schemes, FluidSystem<2> s)
{
    const fs::path dir = writeCase("Rates", schemes);
    Case c(dir);
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    fs::remove_all(dir);
    return s;
}

const std::string riemannViscosity = "artificialViscosity { type riemann; }\n";

// The acceleration the Riemann viscosity adds to the block with these velocities.
std::vector<Vec<2>> viscousPart(const std::function<Vec<2>(const Vec<2>&)>& velocity)
{
    const FluidSystem<2> with = rates(riemannViscosity, block(velocity));
    const FluidSystem<2> without = rates("", block(velocity));
    const auto& a = with.fluid.vector("acceleration");
    const auto& a0 = without.fluid.vector("acceleration");
    std::vector<Vec<2>> d(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - a0[i];
    return d;
}

std::string solverError(const std::string& schemes)
{
    const fs::path dir = writeCase("Bad", schemes);
    Case c(dir);
    FluidSystem<2> s = block(swirl);
    try {
        WcsphSolver<2> solver(c, s);
    } catch (const Error& e) {
        fs::remove_all(dir);
        return e.what();
    }
    fs::remove_all(dir);
    return "no error";
}

} // namespace

TEST(RiemannViscosity, SeparatingPairsFeelNothing)
{
    // A uniform expansion, v = 2 (x - centre): every pair separates.
    const Vec<2> centre(0.5 * n * dx, 0.5 * n * dx);
    const auto d = viscousPart([&](const Vec<2>& x) { return Vec<2>(2.0 * (x - centre)); });
    for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d[i], Vec<2>::Zero()) << "particle " << i;
}

TEST(RiemannViscosity, IsQuadraticInTheVelocitiesBelowTheCap)
{
    // beta = eta dU (eta 3, dU < 1 m/s: below c0 = 20): the pair force is rho beta dU, so
    // velocities a tenth as large give a hundredth of the force, where Monaghan's (linear)
    // would give a tenth.
    const auto d = viscousPart(swirl);
    const auto small = viscousPart([](const Vec<2>& x) { return Vec<2>(0.1 * swirl(x)); });
    Real scale = 0.0;
    for (const Vec<2>& a : d) scale = std::max(scale, a.norm());
    ASSERT_GT(scale, 1.0);
    for (std::size_t i = 0; i < d.size(); ++i) {
        EXPECT_LT((100.0 * small[i] - d[i]).norm(), 1e-9 * scale) << "particle " << i;
    }
}

TEST(RiemannViscosity, ConservesMomentumAndRemovesKineticEnergy)
{
    const FluidSystem<2> s = rates("", block(swirl)); // in the solver's (cell-sorted) order
    const auto d = viscousPart(swirl);
    Vec<2> force = Vec<2>::Zero();
    Real power = 0.0, magnitude = 0.0, bound = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const Real m = s.fluid.mass[i];
        force += m * d[i];
        power += m * s.fluid.velocity[i].dot(d[i]);
        magnitude += m * d[i].norm();
        bound += m * s.fluid.velocity[i].norm() * d[i].norm();
    }
    EXPECT_LT(force.norm(), 1e-13 * magnitude);
    // d(kinetic energy)/dt: each pair's work is -rho beta dU^2 |grad W| V_i V_j < 0.
    EXPECT_LT(power, -0.01 * bound);
}

TEST(RiemannDiffusion, NothingToDiffuseAtUniformPressure)
{
    const FluidSystem<2> with = rates("densityDiffusion { type riemann; }\n", block(swirl));
    const FluidSystem<2> without = rates("densityDiffusion { type none; }\n", block(swirl));
    const auto& r = with.fluid.scalar("densityRate");
    const auto& r0 = without.fluid.scalar("densityRate");
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], r0[i]) << "particle " << i;
}

TEST(RiemannDiffusion, LowersAPressurePeakAndRaisesItsNeighbours)
{
    // Particle `peak`, in the middle of a block at rest, 1% denser than the rest.
    const int peak = n * (n / 2) + n / 2;
    const auto density = [&](int k) { return k == peak ? 1.01 * rho0 : rho0; };
    const FluidSystem<2> s = rates("densityDiffusion { type riemann; }\n", block([](const Vec<2>&) { return Vec<2>::Zero(); }, density));
    const auto& rate = s.fluid.scalar("densityRate");
    // (The solver sorts the particles by cell: find the peak by its id.)
    const std::size_t p = std::size_t(std::find(s.fluid.id.begin(), s.fluid.id.end(), peak) - s.fluid.id.begin());
    ASSERT_LT(p, rate.size());
    const Vec<2> xp = s.fluid.position[p];
    EXPECT_LT(rate[p], 0.0);
    int raised = 0;
    for (std::size_t i = 0; i < rate.size(); ++i) {
        if (i == p) continue;
        const Real r = (s.fluid.position[i] - xp).norm();
        if (r < 2.6 * dx) { // within the kernel's support (2 h)
            EXPECT_GT(rate[i], 0.0) << "neighbour " << i << " at " << r / dx << " dx";
            ++raised;
        } else {
            EXPECT_EQ(rate[i], 0.0) << "particle " << i << " at " << r / dx << " dx";
        }
    }
    EXPECT_GE(raised, 12);
}

TEST(RiemannInput, DeltaWithTheRiemannDiffusionIsAnError)
{
    const std::string e = solverError("densityDiffusion\n{\n    type riemann;\n    delta 0.1;\n}\n");
    EXPECT_NE(e.find("delta"), std::string::npos) << e;
    EXPECT_NE(e.find("system/sphSchemes line 6"), std::string::npos) << e;
}

TEST(RiemannInput, ACorrectedDensityGradientIsAnError)
{
    // Nothing reads it: delta-SPH's density gradient is not computed with the Riemann diffusion.
    const std::string e = solverError("densityDiffusion { type riemann; }\ncorrectedTerms (densityGradient divergence);\n");
    EXPECT_NE(e.find("densityGradient is read by densityDiffusion deltaSPH only"), std::string::npos) << e;
    EXPECT_NE(e.find("system/sphSchemes line 4"), std::string::npos) << e;
}

TEST(RiemannInput, UnknownTypesListTheChoices)
{
    const std::string d = solverError("densityDiffusion { type riemman; }\n");
    EXPECT_NE(d.find("system/sphSchemes line 3"), std::string::npos) << d;
    EXPECT_NE(d.find("none deltaSPH molteniColagrossi riemann"), std::string::npos) << d;
    const std::string v = solverError("artificialViscosity { type riemman; }\n");
    EXPECT_NE(v.find("system/sphSchemes line 3"), std::string::npos) << v;
    EXPECT_NE(v.find("monaghan riemann"), std::string::npos) << v;
}

TEST(RiemannInput, EtaMustBePositive)
{
    const std::string e = solverError("artificialViscosity { type riemann; eta 0; }\n");
    EXPECT_NE(e.find("eta must be positive"), std::string::npos) << e;
    EXPECT_NE(e.find("system/sphSchemes line 3"), std::string::npos) << e;
}
