// Monaghan's artificial viscosity with `walls no` (fluid pairs only): a block sliding uniformly
// over a floor feels no viscous force at all (its fluid pairs have v_ij = 0), so its rates are
// those of alpha 0 to the bit; with the wall pairs (the default) the floor brakes it.
#include "sph/case/Case.hpp"
#include "sph/core/Error.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

const Real rho0 = 1000.0, dx = 0.01;

fs::path writeCase(const std::string& name, const std::string& viscosity)
{
    const fs::path dir = fs::temp_directory_path() / ("sphArtificialViscosity" + name + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict") << "endTime 1; writeInterval 1;\n";
    std::ofstream(dir / "system" / "sphSchemes")
        << "kernel { type cubicSpline; hOverDx 1.3; }\ncorrection { type none; }\n" << viscosity;
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0; equationOfState { type tait; c0 20; gamma 7; }\n";
    return dir;
}

// A 10 x 6 block at rest density moving at (1, 0), on a floor of three rows of wall particles.
FluidSystem<2> slidingBlock()
{
    FluidSystem<2> s;
    s.dx = dx;
    s.fluid.resize(60);
    for (std::size_t k = 0; k < 60; ++k) {
        s.fluid.position[k] = Vec<2>((Real(k % 10) + 0.5) * dx, (Real(k / 10) + 0.5) * dx);
        s.fluid.velocity[k] = Vec<2>(1.0, 0.0);
        s.fluid.density[k] = rho0;
        s.fluid.mass[k] = rho0 * dx * dx;
        s.fluid.id[k] = std::int64_t(k);
    }
    s.wall.resize(3 * 16);
    for (std::size_t k = 0; k < 48; ++k) {
        s.wall.position[k] = Vec<2>((Real(k % 16) - 2.5) * dx, -(Real(k / 16) + 0.5) * dx);
        s.wall.density[k] = rho0;
        s.wall.mass[k] = rho0 * dx * dx;
        s.wall.id[k] = std::int64_t(k);
    }
    return s;
}

std::vector<Vec<2>> accelerations(const std::string& viscosity)
{
    const fs::path dir = writeCase("Block", viscosity);
    Case c(dir);
    FluidSystem<2> s = slidingBlock();
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    fs::remove_all(dir);
    return s.fluid.vector("acceleration");
}

} // namespace

TEST(ArtificialViscosity, WithoutWallPairsASlidingBlockFeelsNoneAndWithThemTheFloorBrakesIt)
{
    const auto none = accelerations("");
    const auto fluidOnly = accelerations("artificialViscosity { alpha 0.1; walls no; }\n");
    const auto withWalls = accelerations("artificialViscosity { alpha 0.1; }\n");
    ASSERT_EQ(none.size(), 60u);
    Real brake = 0.0;
    for (std::size_t i = 0; i < none.size(); ++i) {
        EXPECT_EQ(fluidOnly[i], none[i]) << "particle " << i;
        brake += withWalls[i][0] - none[i][0];
    }
    // The bottom rows approach the floor particles ahead of them: a drag against the motion.
    EXPECT_LT(brake, -1.0) << "summed x acceleration from the wall pairs";
}

TEST(ArtificialViscosity, TheRiemannViscosityWithoutWallPairsLeavesASlidingBlockAlone)
{
    // Zhang, Hu & Adams's limited dissipation (type riemann) acts on compressing pairs only,
    // and a uniformly sliding block has none: with walls no its rates are alpha 0's to the bit.
    const auto none = accelerations("");
    const auto riemann = accelerations("artificialViscosity { type riemann; walls no; }\n");
    ASSERT_EQ(riemann.size(), 60u);
    for (std::size_t i = 0; i < none.size(); ++i) EXPECT_EQ(riemann[i], none[i]) << "particle " << i;
}

TEST(ArtificialViscosity, WallsTakesYesOrNo)
{
    const fs::path dir = writeCase("Bad", "artificialViscosity\n{\n    alpha 0.1;\n    walls maybe;\n}\n");
    Case c(dir);
    FluidSystem<2> s = slidingBlock();
    try {
        WcsphSolver<2> solver(c, s);
        ADD_FAILURE() << "no error for walls maybe";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("walls"), std::string::npos) << m;
        EXPECT_NE(m.find("system/sphSchemes line 6"), std::string::npos) << m; // after the kernel and correction lines
        EXPECT_NE(m.find("yes no"), std::string::npos) << m;
    }
    fs::remove_all(dir);
}
