// A run restarted from a time directory (startFrom latestTime) must reproduce the uninterrupted
// run's next write to 1e-12, continue the .pvd series and the function-object files without
// duplicates. Runs the real time loop on a small dam break.
#include "sph/case/Case.hpp"
#include "sph/io/ParticleIO.hpp"
#include "sph/io/PvdSeries.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/FlowRun.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

void writeCase(const fs::path& dir)
{
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict")
        << "startFrom startTime; endTime 0.06; writeInterval 0.02;\n"
        << "functions { front { type surgeFront; L 0.2; } }\n";
    std::ofstream(dir / "system" / "sphSchemes")
        << "kernel { type cubicSpline; hOverDx 1.3; }\ncorrection { type fpm; maxConditionNumber 20; }\n"
        << "densityDiffusion { type deltaSPH; delta 0.1; }\nartificialViscosity { alpha 0.02; }\n";
    std::ofstream(dir / "system" / "particleDict")
        << "dimension 2; dx 0.02;\n"
        << "fluid { blocks ( { min (0 0); max (0.2 0.4); } ); pressure hydrostatic; freeSurface 0.4; }\n"
        << "walls ( { type box; min (0 0); max (1.0 0.6); layers 3; open (top); } );\n";
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0.001; equationOfState { type tait; c0 28; gamma 7; }\n";
    std::ofstream(dir / "constant" / "g") << "value (0 -9.81);\n";
    Case c(dir);
    FluidSystem<2> s;
    s.gravity = Vec<2>(0.0, -9.81);
    generateParticles<2>(c.dict("system/particleDict"), c.dict("constant/physicalProperties"), s);
    writeVtp(dir / "0" / "fluid.vtp", s.fluid, 0.0);
    writeVtp(dir / "0" / "wall.vtp", s.wall, 0.0);
}

std::vector<std::string> dataRows(const fs::path& file)
{
    std::ifstream in(file);
    std::vector<std::string> rows;
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line[0] != '#') rows.push_back(line.substr(0, line.find(' ')));
    }
    return rows;
}

} // namespace

TEST(Restart, ContinuesExactlyWhereTheUninterruptedRunWas)
{
    const fs::path base = fs::temp_directory_path() / ("sphRestart" + std::to_string(::getpid()));
    const fs::path full = base / "full", restarted = base / "restarted";
    writeCase(full);
    {
        Case c(full);
        runFlow<2>(c, "test");
    }
    // The restarted case: the same run stopped after its write at 0.04, resumed from there.
    fs::create_directories(restarted);
    fs::copy(full, restarted, fs::copy_options::recursive);
    fs::remove_all(restarted / "0.06");
    {
        Case c(restarted, {{"system/controlDict", "startFrom", "latestTime"}});
        runFlow<2>(c, "test");
    }
    ParticleSet<2> a, b;
    EXPECT_EQ(readVtp(full / "0.06" / "fluid.vtp", a), readVtp(restarted / "0.06" / "fluid.vtp", b));
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 100u);
    Real worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.id[i], b.id[i]);
        worst = std::max(worst, (a.position[i] - b.position[i]).norm() / 0.02);
        worst = std::max(worst, (a.velocity[i] - b.velocity[i]).norm());
        worst = std::max(worst, std::abs(a.density[i] - b.density[i]) / 1000.0);
    }
    EXPECT_LT(worst, 1e-12);
    // The particles moved: the comparison is not of two copies of the initial state.
    ParticleSet<2> initial;
    readVtp(full / "0" / "fluid.vtp", initial);
    Real moved = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) moved = std::max(moved, a.velocity[i].norm());
    EXPECT_GT(moved, 0.1);

    // The series and the function object continue without duplicates.
    PvdSeries pvd(restarted, "fluid");
    ASSERT_TRUE(pvd.load());
    std::set<Real> times;
    for (const auto& e : pvd.entries()) EXPECT_TRUE(times.insert(e.time).second) << e.time;
    EXPECT_EQ(pvd.entries().size(), 3u); // 0.02 0.04 0.06 (this test wrote 0/ without a series)
    const auto rowsFull = dataRows(full / "postProcessing" / "front" / "0" / "front.dat");
    const auto rowsRestarted = dataRows(restarted / "postProcessing" / "front" / "0" / "front.dat");
    EXPECT_EQ(rowsFull, rowsRestarted);
    fs::remove_all(base);
}
