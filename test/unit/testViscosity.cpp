// The laminar (Morris) viscous term and its renormalised form (`correctedTerms (... viscosity)`,
// WcsphSolver.hpp):
//  - on a lattice, at a particle with full support, the renormalised term gives nu times the exact
//    Laplacian of |x|^2 (2 Dim) to the r -> 0 guard's 1e-6 (the plain term is off by the kernel's
//    discretisation error: the test can fail);
//  - the renormalised pair term stays antisymmetric: an isolated jittered block with random
//    velocities has sum_i m_i a_i = 0 to round-off.
#include "sph/case/Case.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

const Real mu = 10.0, rho0 = 1000.0, dx = 0.01;

fs::path writeCase(const std::string& name, const std::string& schemes)
{
    const fs::path dir = fs::temp_directory_path() / ("sphViscosity" + name + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict") << "endTime 1; writeInterval 1;\n";
    std::ofstream(dir / "system" / "sphSchemes") << "kernel { type wendlandC2; hOverDx 2.0; }\n" << schemes;
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 10; equationOfState { type tait; c0 10; gamma 1; }\n";
    return dir;
}

// A (2m+1)^2 lattice centred on the origin, at rest pressure (rho0), velocity (|x|^2, 0) or random.
FluidSystem<2> lattice(int m, Real jitter, bool random)
{
    FluidSystem<2> s;
    s.dx = dx;
    const int n = 2 * m + 1;
    s.fluid.resize(std::size_t(n * n));
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<Real> u(-1.0, 1.0);
    for (int k = 0; k < n * n; ++k) {
        const std::size_t i = std::size_t(k);
        const Vec<2> x((k % n - m + jitter * u(rng)) * dx, (k / n - m + jitter * u(rng)) * dx);
        s.fluid.position[i] = x;
        s.fluid.velocity[i] = random ? Vec<2>(u(rng), u(rng)) : Vec<2>(x.squaredNorm(), 0.0);
        s.fluid.density[i] = rho0;
        s.fluid.mass[i] = rho0 * dx * dx;
        s.fluid.id[i] = k;
    }
    return s;
}

// The x acceleration of the particle at the origin for v = (|x|^2, 0).
Real centreAcceleration(const std::string& schemes)
{
    const fs::path dir = writeCase("Centre", schemes);
    Case c(dir);
    FluidSystem<2> s = lattice(6, 0.0, false);
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    const auto& a = s.fluid.vector("acceleration");
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        if (s.fluid.position[i].squaredNorm() < 1e-20) {
            fs::remove_all(dir);
            return a[i][0];
        }
    }
    ADD_FAILURE() << "no particle at the origin";
    return 0.0;
}

TEST(Viscosity, RenormalisedTermIsExactForTheLaplacianOfRSquared)
{
    const Real exact = mu / rho0 * 4.0; // nu * laplacian(x^2 + y^2)
    for (const std::string correction : {"none", "kernelGradientCorrection", "kgf"}) {
        const std::string terms = correction == "none" ? "(densityGradient" : "(pressureGradient divergence densityGradient";
        const Real plain = centreAcceleration("correction { type " + correction + "; }\ncorrectedTerms " + terms + ");\n");
        const Real renormalised =
            centreAcceleration("correction { type " + correction + "; }\ncorrectedTerms " + terms + " viscosity);\n");
        EXPECT_NEAR(renormalised / exact, 1.0, 1e-5) << correction;
        // The plain term: 0.08% low on this lattice (more on the disordered particles of a flow).
        EXPECT_GT(std::abs(plain / exact - 1.0), 5e-4) << correction << ": the plain term is not exact";
    }
}

TEST(Viscosity, RenormalisedTermConservesMomentum)
{
    const fs::path dir = writeCase("Momentum", "correction { type kernelGradientCorrection; }\ncorrectedForm reverse;\n"
                                               "correctedTerms (pressureGradient divergence densityGradient viscosity);\n");
    Case c(dir);
    FluidSystem<2> s = lattice(8, 0.2, true);
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    const auto& a = s.fluid.vector("acceleration");
    Vec<2> total = Vec<2>::Zero();
    Real scale = 0.0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        total += s.fluid.mass[i] * a[i];
        scale += s.fluid.mass[i] * a[i].norm();
    }
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(total.norm() / scale, 1e-13);
    fs::remove_all(dir);
}

} // namespace
