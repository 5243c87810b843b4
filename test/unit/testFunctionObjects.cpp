// Function objects surgeFront, columnHeight, energy and probes, built through the registry from
// a controlDict-like dictionary on hand-made particle blocks; the .dat files are read back and
// compared with closed-form values (front of a block, Martin & Moyce scalings, lattice sums of
// kinetic and potential energy, Shepard interpolation of constant and linear pressure fields),
// plus write control, restart continuation, the keyword errors, and the -parallel path: the
// parts of a system split in two, with halos, combine to the whole system's row.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Error.hpp"
#include "sph/functionObjects/FunctionObject.hpp"
#include "sph/physics/FluidSystem.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using sph::Dictionary;
using sph::FluidSystem;
using sph::FunctionObject;
using sph::FunctionObjectContext;
using sph::Real;

class TempDir {
public:
    TempDir()
    {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        path_ = fs::temp_directory_path()
              / ("sphFO-" + std::to_string(::getpid()) + "-" + std::to_string(stamp) + "-"
                 + std::to_string(counter++));
        fs::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

struct DatFile {
    std::string header;
    std::vector<std::vector<Real>> rows;
};

DatFile readDat(const fs::path& file)
{
    std::ifstream in(file);
    EXPECT_TRUE(in.good()) << file;
    DatFile out;
    for (std::string line; std::getline(in, line);) {
        if (line.empty()) continue;
        if (line[0] == '#') {
            out.header = line;
            continue;
        }
        std::istringstream words(line);
        std::vector<Real> row;
        for (std::string w; words >> w;) row.push_back(std::strtod(w.c_str(), nullptr));
        out.rows.push_back(row);
    }
    return out;
}

// A block of nx x ny particles on a lattice of spacing dx, centres origin + (i + 1/2, j + 1/2) dx,
// mass rho0 dx^2, density rho0; water-like dam-break constants.
FluidSystem<2> block(int nx, int ny, Real dx, sph::Vec<2> origin = sph::Vec<2>::Zero())
{
    FluidSystem<2> s;
    s.dx = dx;
    s.rho0 = 1000.0;
    s.gravity = sph::Vec<2>(0.0, -9.81);
    s.fluid.resize(std::size_t(nx) * std::size_t(ny));
    std::size_t k = 0;
    for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < ny; ++j, ++k) {
            s.fluid.position[k] = origin + sph::Vec<2>((i + 0.5) * dx, (j + 0.5) * dx);
            s.fluid.mass[k] = s.rho0 * dx * dx;
            s.fluid.density[k] = s.rho0;
        }
    }
    return s;
}

void addParticle(FluidSystem<2>& s, Real x, Real y)
{
    const std::size_t n = s.fluid.size();
    s.fluid.resize(n + 1);
    s.fluid.position[n] = sph::Vec<2>(x, y);
    s.fluid.mass[n] = s.rho0 * s.dx * s.dx;
    s.fluid.density[n] = s.rho0;
}

FunctionObjectContext contextIn(const TempDir& dir)
{
    FunctionObjectContext c;
    c.caseRoot = dir.path();
    return c;
}

std::vector<std::unique_ptr<FunctionObject>> build(const std::string& text,
                                                   const FunctionObjectContext& c)
{
    return FunctionObject::New(Dictionary::parse(text, "system/controlDict"), c);
}

// Builds one function object, writes one row of s, returns the file.
DatFile runOnce(const std::string& text, const FluidSystem<2>& s, const std::string& name)
{
    TempDir dir;
    auto fos = build(text, contextIn(dir));
    EXPECT_EQ(fos.size(), 1u);
    for (auto& fo : fos) fo->execute(s);
    for (auto& fo : fos) fo->flush(); // rows are buffered between outputs
    return readDat(dir.path() / "postProcessing" / name / "0" / (name + ".dat"));
}

// The file holds 12 significant digits.
void expectClose(Real actual, Real expected)
{
    EXPECT_NEAR(actual, expected, 1e-11 * std::max(1.0, std::abs(expected)));
}

// Sum of (i + 1/2)^2 over i = 0 .. n-1.
Real sumOfSquares(int n) { return n * (4.0 * n * n - 1.0) / 12.0; }

// ---- surgeFront -------------------------------------------------------------------------------

TEST(SurgeFront, BlockOfWidthLHasZOneAndMartinMoyceTime)
{
    auto s = block(10, 20, 0.05); // 0.5 m x 1.0 m
    s.time = 0.1;
    const auto f = runOnce("front { type surgeFront; L 0.5; }", s, "front");
    EXPECT_EQ(f.header, "# time xFront T Z");
    ASSERT_EQ(f.rows.size(), 1u);
    ASSERT_EQ(f.rows[0].size(), 4u);
    expectClose(f.rows[0][0], 0.1);
    expectClose(f.rows[0][1], 0.5); // centre 0.475 + dx/2
    expectClose(f.rows[0][2], 0.1 * std::sqrt(2.0 * 9.81 / 0.5));
    expectClose(f.rows[0][3], 1.0);
}

TEST(SurgeFront, WallPositionAndFrontOffsetShiftTheFront)
{
    auto s = block(10, 20, 0.05, sph::Vec<2>(0.1, 0.0));
    const auto shifted = runOnce("front { type surgeFront; L 0.5; wallPosition 0.1; }", s, "front");
    expectClose(shifted.rows.at(0).at(1), 0.5);
    const auto pysph = runOnce("front { type surgeFront; L 0.5; wallPosition 0.1; frontOffset 0; }",
                               s, "front");
    expectClose(pysph.rows.at(0).at(1), 0.475);
    expectClose(pysph.rows.at(0).at(3), 0.95);
}

TEST(SurgeFront, IsolatedSplashParticleIsIgnoredUnlessSwitchedOff)
{
    auto s = block(10, 20, 0.05);
    addParticle(s, 1.2, 0.3); // alone: nearest fluid particle 0.7 m away
    const auto dflt = runOnce("front { type surgeFront; L 0.5; }", s, "front");
    expectClose(dflt.rows.at(0).at(1), 0.5);
    const auto off = runOnce("front { type surgeFront; L 0.5; splashDistance 0; }", s, "front");
    expectClose(off.rows.at(0).at(1), 1.225);
    expectClose(off.rows.at(0).at(3), 1.225 / 0.5);

    // Two particles 0.04 apart are a droplet, not spray: the farther one is the front.
    addParticle(s, 1.24, 0.3);
    const auto pair = runOnce("front { type surgeFront; L 0.5; }", s, "front");
    expectClose(pair.rows.at(0).at(1), 1.265);
}

// The largest x of the particles with another particle closer than d (brute force).
Real attachedFront(const FluidSystem<2>& s, Real d)
{
    const auto& x = s.fluid.position;
    Real front = -1e300;
    for (std::size_t i = 0; i < x.size(); ++i) {
        bool near = false;
        for (std::size_t j = 0; j < x.size(); ++j) near = near || (j != i && (x[j] - x[i]).norm() < d);
        if (near) front = std::max(front, x[i][0]);
    }
    return front;
}

TEST(SurgeFront, SprayAheadOfALargeBlockIsSkippedAsByABruteForceSearch)
{
    // Enough particles for the parallel scans, and more spray than the first batches of
    // candidates hold: 40 lone particles (two of them at the same x), then a pair.
    auto s = block(40, 40, 0.05);
    for (int k = 0; k < 40; ++k) addParticle(s, 3.0 + 0.2 * (k % 20), 0.3 + 0.5 * (k / 20));
    addParticle(s, 7.0, 5.0);
    addParticle(s, 7.0, 6.0);
    const auto lone = runOnce("front { type surgeFront; L 0.5; }", s, "front");
    expectClose(lone.rows.at(0).at(1), attachedFront(s, 0.1) + 0.025);
    expectClose(lone.rows.at(0).at(1), 2.0);
    addParticle(s, 2.5, 0.3);
    addParticle(s, 2.54, 0.3);
    const auto pair = runOnce("front { type surgeFront; L 0.5; }", s, "front");
    expectClose(pair.rows.at(0).at(1), attachedFront(s, 0.1) + 0.025);
    expectClose(pair.rows.at(0).at(1), 2.565);
    const auto off = runOnce("front { type surgeFront; L 0.5; splashDistance 0; }", s, "front");
    expectClose(off.rows.at(0).at(1), 7.025);
}

TEST(SurgeFront, NoFluidGivesNaN)
{
    FluidSystem<2> s;
    s.dx = 0.05;
    s.time = 0.2;
    const auto f = runOnce("front { type surgeFront; L 0.5; }", s, "front");
    ASSERT_EQ(f.rows.size(), 1u);
    EXPECT_TRUE(std::isnan(f.rows[0][1]));
    EXPECT_TRUE(std::isnan(f.rows[0][3]));
    expectClose(f.rows[0][2], 0.0); // no gravity
}

// ---- columnHeight -----------------------------------------------------------------------------

TEST(ColumnHeight, BlockHeightAtTheWallIgnoringParticlesOutsideTheBand)
{
    auto s = block(10, 20, 0.05);
    for (int j = 20; j < 30; ++j) addParticle(s, 0.325, (j + 0.5) * 0.05); // a tower at x = 0.325
    addParticle(s, 0.025, 1.6);                                            // spray above the wall
    s.time = 0.3;
    const auto f = runOnce("height { type columnHeight; H 1.0; L 0.5; }", s, "height");
    EXPECT_EQ(f.header, "# time height tau H");
    ASSERT_EQ(f.rows.size(), 1u);
    expectClose(f.rows[0][1], 1.0);
    expectClose(f.rows[0][2], 0.3 * std::sqrt(9.81 / 0.5));
    expectClose(f.rows[0][3], 1.0);

    // A band reaching the tower, and the spray counted, each change the answer.
    const auto wide = runOnce("height { type columnHeight; H 1.0; L 0.5; band 0.4; }", s, "height");
    expectClose(wide.rows.at(0).at(1), 1.5);
    const auto spray = runOnce("height { type columnHeight; H 2.0; L 0.5; splashDistance 0; "
                               "floorPosition 0.1; frontOffset 0; }",
                               s, "height");
    expectClose(spray.rows.at(0).at(1), 1.5);
    expectClose(spray.rows.at(0).at(3), 0.75);
}

TEST(ColumnHeight, OneDimensionalCaseIsAnError)
{
    TempDir dir;
    auto c = contextIn(dir);
    c.dimension = 1;
    EXPECT_THROW(build("height { type columnHeight; H 1; L 0.5; }", c), sph::Error);
}

// ---- energy -----------------------------------------------------------------------------------

TEST(Energy, KineticAndPotentialEnergyOfALatticeBlock)
{
    const int nx = 10, ny = 20;
    const Real dx = 0.05, m = 1000.0 * dx * dx, g = 9.81;
    auto s = block(nx, ny, dx);
    for (std::size_t k = 0; k < s.fluid.size(); ++k) {
        const auto& x = s.fluid.position[k];
        s.fluid.velocity[k] = sph::Vec<2>(x[1], -x[0]); // rigid rotation, |v|^2 = x^2 + y^2
    }
    s.wall.resize(5); // wall particles carry no energy
    for (std::size_t k = 0; k < 5; ++k) {
        s.wall.mass[k] = 1.0e6;
        s.wall.velocity[k] = sph::Vec<2>(3.0, 0.0);
        s.wall.position[k] = sph::Vec<2>(0.0, 10.0);
    }
    const Real sumX2 = ny * dx * dx * sumOfSquares(nx);
    const Real sumY2 = nx * dx * dx * sumOfSquares(ny);
    const Real kinetic = 0.5 * m * (sumX2 + sumY2);
    const Real mass = m * nx * ny, H = ny * dx, W = nx * dx;

    const auto f = runOnce("e { type energy; }", s, "e");
    EXPECT_EQ(f.header, "# time kinetic potential total");
    ASSERT_EQ(f.rows.size(), 1u);
    expectClose(f.rows[0][1], kinetic);
    expectClose(f.rows[0][2], mass * g * H / 2.0); // centre of mass at H/2
    expectClose(f.rows[0][3], kinetic + mass * g * H / 2.0);

    const auto ref = runOnce("e { type energy; referenceLevel 0.2; }", s, "e");
    expectClose(ref.rows.at(0).at(2), mass * g * (H / 2.0 - 0.2));

    // Gravity along -x: the height is x.
    s.gravity = sph::Vec<2>(-g, 0.0);
    const auto sideways = runOnce("e { type energy; }", s, "e");
    expectClose(sideways.rows.at(0).at(2), mass * g * W / 2.0);
}

// ---- probes -----------------------------------------------------------------------------------

TEST(Probes, ShepardRecoversConstantAndLinearPressureAndDryPointsAreNaN)
{
    auto s = block(20, 20, 0.05); // [0, 1] x [0, 1]
    const std::string dict = "p { type probes; points ((0.5 0.5) (0.4321 0.3456) (0.5 0.99) "
                             "(3 0.2) (0.025 0.975)); }";
    for (std::size_t k = 0; k < s.fluid.size(); ++k) s.fluid.pressure[k] = 7.0;
    const auto c = runOnce(dict, s, "p");
    EXPECT_EQ(c.header, "# time p0 p1 p2 p3 p4");
    ASSERT_EQ(c.rows.size(), 1u);
    for (int k : {1, 2, 3, 5}) expectClose(c.rows[0].at(k), 7.0); // C0, at the surface too
    EXPECT_TRUE(std::isnan(c.rows[0].at(4)));

    // Hydrostatic p = 1000 + 9810 (1 - y).
    for (std::size_t k = 0; k < s.fluid.size(); ++k)
        s.fluid.pressure[k] = 1000.0 + 9810.0 * (1.0 - s.fluid.position[k][1]);
    const auto lin = runOnce(dict, s, "p");
    ASSERT_EQ(lin.rows.size(), 1u);
    expectClose(lin.rows[0][1], 1000.0 + 9810.0 * 0.5);                          // symmetric
    // Off the lattice's symmetry points Shepard errs by grad p times the offset of the weighted
    // centroid of the neighbours: here 0.27 % of (grad p) dx.
    EXPECT_NEAR(lin.rows[0][2], 1000.0 + 9810.0 * (1.0 - 0.3456), 5e-3 * 9810.0 * 0.05);
    EXPECT_TRUE(std::isnan(lin.rows[0][4]));
    // At the free surface Shepard sees only the particles below: biased upwards.
    EXPECT_GT(lin.rows[0][3], 1000.0 + 9810.0 * 0.01 + 0.1 * 9810.0 * 0.05);
}

TEST(Probes, RadiusDecidesWhetherAPointIsDry)
{
    auto s = block(20, 20, 0.05);
    for (std::size_t k = 0; k < s.fluid.size(); ++k) s.fluid.pressure[k] = 3.0;
    // The nearest particle centre (0.975, 0.975) is 0.1 * sqrt(2) = 0.1414 from (1.075, 1.075).
    const auto inside = runOnce("p { type probes; points ((1.075 1.075)); radius 0.15; }", s, "p");
    expectClose(inside.rows.at(0).at(1), 3.0);
    const auto dry = runOnce("p { type probes; points ((1.075 1.075)); }", s, "p"); // 2.6 dx = 0.13
    EXPECT_TRUE(std::isnan(dry.rows.at(0).at(1)));
}

TEST(Probes, PointWithWrongDimensionIsAnErrorNamingIt)
{
    TempDir dir;
    try {
        build("p\n{\n    type probes;\n    points ((0.1 0.05) (3 0.2 1));\n}\n", contextIn(dir));
        FAIL() << "no error";
    } catch (const sph::Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("Probe point 1"), std::string::npos) << msg;
        EXPECT_NE(msg.find("(3 0.2 1)"), std::string::npos) << msg;
        EXPECT_NE(msg.find("2D"), std::string::npos) << msg;
        EXPECT_NE(msg.find("system/controlDict line 4"), std::string::npos) << msg;
    }
    EXPECT_FALSE(fs::exists(dir.path() / "postProcessing")) << "no file for a rejected probe";
}

TEST(Probes, ThreeDimensionalSystemForTwoDimensionalPointsIsAnError)
{
    TempDir dir;
    auto fos = build("p { type probes; points ((0.1 0.05)); radius 0.1; }", contextIn(dir));
    FluidSystem<3> s3;
    EXPECT_THROW(fos.at(0)->execute(s3), sph::Error);
}

// A thin wall at x = 0.5 idealised: fluid on both sides of the plane, p = 1000 + 9810 (1 - y) on
// the left, 4000 more on the right. On the plane, a probe with normal -x returns the left field
// and one with +x the right one (exactly: each half is symmetric in y about the point); the
// plain probe their mean. A normal pointing out of the fluid leaves the point dry.
TEST(Probes, NormalsSampleOnlyTheFluidOnTheirSide)
{
    auto s = block(20, 20, 0.05); // [0, 1] x [0, 1]
    auto left = [](Real y) { return 1000.0 + 9810.0 * (1.0 - y); };
    for (std::size_t k = 0; k < s.fluid.size(); ++k) {
        const sph::Vec<2> x = s.fluid.position[k];
        s.fluid.pressure[k] = left(x[1]) + (x[0] > 0.5 ? 4000.0 : 0.0);
    }
    const std::string points = "points ((0.5 0.5) (0.5 0.5) (1 0.5) (1 0.5) (0.5 0.3456));";
    const auto plain = runOnce("p { type probes; " + points + " }", s, "p");
    const auto sided = runOnce("p { type probes; " + points
                                   + " normals ((-1 0) (1 0) (1 0) (-1 0) (-2 0)); }", s, "p");
    ASSERT_EQ(plain.rows.size(), 1u);
    ASSERT_EQ(sided.rows.size(), 1u);
    const auto& p = plain.rows[0];
    const auto& q = sided.rows[0];
    expectClose(q.at(1), left(0.5));
    expectClose(q.at(2), left(0.5) + 4000.0);
    expectClose(p.at(1), left(0.5) + 2000.0); // both sides, mirror weights
    EXPECT_TRUE(std::isnan(q.at(3)));         // nothing beyond the block's right face
    expectClose(q.at(4), p.at(4));            // the right face: all its fluid is on -x anyway
    // Off the symmetry point the one-sided value errs as Shepard does (0.27 % of (grad p) dx,
    // see above), not by the 2000 the plain probe mixes in; the normal's length does not matter.
    EXPECT_NEAR(q.at(5), left(0.3456), 5e-3 * 9810.0 * 0.05);
    EXPECT_GT(p.at(5), left(0.3456) + 1900.0);

    // One normal for every point: the same as repeating it.
    const auto all = runOnce("p { type probes; points ((0.5 0.5) (0.5 0.3456)); normal (-1 0); }", s, "p");
    ASSERT_EQ(all.rows.size(), 1u);
    EXPECT_EQ(all.rows[0].at(1), q.at(1));
    EXPECT_EQ(all.rows[0].at(2), q.at(5));
}

TEST(Probes, PointInsideAWallIsAnErrorAndAPointOnItsFaceIsNot)
{
    // Fluid on [0, 1]^2, a wall of two layers to its right: particles at x = 1.025 and 1.075.
    auto s = block(20, 20, 0.05);
    s.wall.resize(40);
    for (std::size_t k = 0; k < 40; ++k) {
        s.wall.position[k] = sph::Vec<2>(1.025 + 0.05 * Real(k / 20), 0.025 + 0.05 * Real(k % 20));
        s.wall.id[k] = std::int64_t(k);
    }
    // On the face (x = 1, dx/2 from the first layer) and in the fluid: fine.
    const auto ok = runOnce("p { type probes; points ((1 0.5) (0.5 0.5)); normal (-1 0); }", s, "p");
    ASSERT_EQ(ok.rows.size(), 1u);
    EXPECT_TRUE(std::isfinite(ok.rows[0].at(1)));
    // 0.3 dx into the wall, between two rows of its particles: an error naming the point, the
    // entry and the wall particle.
    try {
        runOnce("p { type probes; points ((0.5 0.5) (1.015 0.51)); }", s, "p");
        ADD_FAILURE() << "no error for a point inside the wall";
    } catch (const sph::Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("Probe point 1 (1.015  0.51)"), std::string::npos) << m;
        EXPECT_NE(m.find("lies inside a wall"), std::string::npos) << m;
        EXPECT_NE(m.find("entry 'p/points'"), std::string::npos) << m;
    }
}

TEST(Probes, BadNormalsAreErrorsNamingTheEntry)
{
    TempDir dir;
    const auto message = [&](const std::string& text) {
        try {
            build(text, contextIn(dir));
        } catch (const sph::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string head = "p\n{\n    type probes;\n    points ((0.1 0.05) (3 0.2));\n";
    std::string e = message(head + "    normals ((1 0));\n}\n");
    EXPECT_NE(e.find("1 normals for 2 points"), std::string::npos) << e;
    EXPECT_NE(e.find("system/controlDict line 5, entry 'p/normals'"), std::string::npos) << e;
    e = message(head + "    normals ((1 0)\n (0 1 0));\n}\n");
    EXPECT_NE(e.find("Probe normal 1 (0 1 0) has 3 components, but the case is 2D"), std::string::npos) << e;
    EXPECT_NE(e.find("system/controlDict line 6, entry 'p/normals'"), std::string::npos) << e;
    e = message(head + "    normals ((1 0) (0 0));\n}\n");
    EXPECT_NE(e.find("Probe normal 1 (0 0) is zero"), std::string::npos) << e;
    e = message(head + "    normal (0 0);\n}\n");
    EXPECT_NE(e.find("is zero, in system/controlDict line 5, entry 'p/normal'"), std::string::npos) << e;
    e = message(head + "    normal (1 0 0);\n}\n");
    EXPECT_NE(e.find("has 3 components"), std::string::npos) << e;
    e = message(head + "    normal (1 0);\n    normals ((1 0) (1 0));\n}\n");
    EXPECT_NE(e.find("not both"), std::string::npos) << e;
    EXPECT_NE(e.find("line 6"), std::string::npos) << e;
    e = message(head + "    normls ((1 0) (1 0));\n}\n");
    EXPECT_NE(e.find("did you mean 'normals'"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir.path() / "postProcessing")) << "no file for a rejected probe";
}

// ---- common behaviour -------------------------------------------------------------------------

TEST(FunctionObjects, AllFourAreRegisteredAndBuiltFromOneDictionary)
{
    for (const char* key : {"surgeFront", "columnHeight", "energy", "probes"})
        EXPECT_TRUE(FunctionObject::registry().contains(key)) << key;
    TempDir dir;
    auto fos = build("front { type surgeFront; L 0.5; }\n"
                     "height { type columnHeight; H 1; L 0.5; }\n"
                     "e { type energy; writeEvery 3; }\n"
                     "p { type probes; points ((0.1 0.05)); }\n",
                     contextIn(dir));
    ASSERT_EQ(fos.size(), 4u);
    EXPECT_EQ(fos[0]->name(), "front");
    EXPECT_EQ(fos[3]->name(), "p");
    const auto s = block(4, 4, 0.05);
    for (auto& fo : fos) fo->execute(s);
    for (auto& fo : fos) fo->flush();
    for (const char* n : {"front", "height", "e", "p"}) {
        const auto f = readDat(dir.path() / "postProcessing" / n / "0" / (std::string(n) + ".dat"));
        EXPECT_EQ(f.rows.size(), 1u) << n;
    }
}

TEST(FunctionObjects, WriteEveryTwoWritesEverySecondStep)
{
    TempDir dir;
    auto fos = build("e { type energy; writeEvery 2; }", contextIn(dir));
    auto s = block(2, 2, 0.1);
    for (int step = 0; step <= 5; ++step) {
        s.step = step;
        s.time = 0.01 * step;
        fos.at(0)->execute(s);
    }
    fos.at(0)->flush();
    const auto f = readDat(dir.path() / "postProcessing/e/0/e.dat");
    ASSERT_EQ(f.rows.size(), 3u);
    expectClose(f.rows[0][0], 0.0);
    expectClose(f.rows[1][0], 0.02);
    expectClose(f.rows[2][0], 0.04);
}

TEST(FunctionObjects, RestartAppendsWithoutDuplicatingRows)
{
    TempDir dir;
    const std::string text = "front { type surgeFront; L 0.5; }";
    auto s = block(10, 4, 0.05);
    {
        auto fos = build(text, contextIn(dir));
        for (int step = 0; step <= 3; ++step) {
            s.step = step;
            s.time = 0.1 * step;
            fos.at(0)->execute(s);
        }
    }
    auto c = contextIn(dir);
    c.restart = true;
    c.startTime = 0.2;
    c.startTimeName = "0.2";
    s = block(12, 4, 0.05); // the restarted run's front is at 0.6
    {
        auto fos = build(text, c);
        for (int step = 2; step <= 4; ++step) {
            s.step = step;
            s.time = 0.1 * step;
            fos.at(0)->execute(s);
        }
    }
    const auto f = readDat(dir.path() / "postProcessing/front/0/front.dat");
    EXPECT_EQ(f.header, "# time xFront T Z");
    ASSERT_EQ(f.rows.size(), 5u);
    const Real front[] = {0.5, 0.5, 0.6, 0.6, 0.6};
    for (int k = 0; k < 5; ++k) {
        expectClose(f.rows[k][0], 0.1 * k);
        expectClose(f.rows[k][1], front[k]);
    }
    EXPECT_FALSE(fs::exists(dir.path() / "postProcessing/front/0.2"));
}

TEST(FunctionObjects, UnknownKeywordIsAnErrorNamingItAndWritesNoFile)
{
    TempDir dir;
    try {
        build("front\n{\n    type surgeFront;\n    L 0.5;\n    wallPostion 0.1;\n}\n",
              contextIn(dir));
        FAIL() << "no error";
    } catch (const sph::Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("wallPostion"), std::string::npos) << msg;
        EXPECT_NE(msg.find("system/controlDict line 5"), std::string::npos) << msg;
        EXPECT_NE(msg.find("did you mean 'wallPosition'"), std::string::npos) << msg;
    }
    EXPECT_FALSE(fs::exists(dir.path() / "postProcessing"));
}

TEST(FunctionObjects, MissingOrInvalidKeywordsAreErrors)
{
    TempDir dir;
    const auto c = contextIn(dir);
    const auto message = [&](const std::string& text) {
        try {
            build(text, c);
        } catch (const sph::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("front { type surgeFront; }").find("Missing entry 'L'"), std::string::npos);
    EXPECT_NE(message("front { type surgeFront; L -1; }").find("positive"), std::string::npos);
    EXPECT_NE(message("h { type columnHeight; L 0.5; }").find("'H'"), std::string::npos);
    EXPECT_NE(message("h { type columnHeight; H 1; L 0.5; band 0; }").find("band"),
              std::string::npos);
    EXPECT_NE(message("p { type probes; points (); }").find("at least one"), std::string::npos);
    EXPECT_NE(message("p { type probes; points ((1 1)); radius -1; }").find("radius"),
              std::string::npos);
    EXPECT_NE(message("e { type energy; writeEvery 0; }").find("writeEvery"), std::string::npos);
}

TEST(FunctionObjects, DefaultsInParticleSpacingsNeedTheSpacing)
{
    TempDir dir;
    auto fos = build("front { type surgeFront; L 0.5; }", contextIn(dir));
    auto s = block(2, 2, 0.05);
    s.dx = 0.0;
    EXPECT_THROW(fos.at(0)->execute(s), sph::Error);
}

} // namespace

TEST(FunctionObjects, WriteIntervalWritesTheFirstStepAtOrAfterEachMultiple)
{
    TempDir dir;
    auto fos = build("e { type energy; writeInterval 0.025; }", contextIn(dir));
    auto s = block(2, 2, 0.1);
    // Steps of 0.01 s: multiples of 0.025 are reached at 0, 0.03, 0.05, 0.08, 0.1 (0.05 and
    // 0.1 exactly, up to round-off).
    for (int step = 0; step <= 10; ++step) {
        s.step = step;
        s.time = 0.01 * step;
        fos.at(0)->execute(s);
    }
    fos.at(0)->flush();
    const auto f = readDat(dir.path() / "postProcessing/e/0/e.dat");
    ASSERT_EQ(f.rows.size(), 5u);
    const Real expected[] = {0.0, 0.03, 0.05, 0.08, 0.1};
    for (std::size_t k = 0; k < 5; ++k) expectClose(f.rows[k][0], expected[k]);
}

TEST(FunctionObjects, WriteIntervalAndWriteEveryTogetherAreAnError)
{
    TempDir dir;
    try {
        build("e { type energy; writeEvery 2; writeInterval 0.1; }", contextIn(dir));
        FAIL() << "expected an error";
    } catch (const sph::Error& e) {
        EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("system/controlDict line 1"), std::string::npos) << e.what();
    }
}

TEST(PressureNoise, SmoothFieldIsQuietAndACheckerboardIsItsAmplitude)
{
    // 40 x 40 lattice, dx 0.01: p linear in y (hydrostatic-like, 1e4 Pa over the block); then
    // the same plus a checkerboard +-A. Shepard smoothing reproduces the linear field inside
    // (a one-sided bias only near the edges) and averages the checkerboard out.
    auto s = block(40, 40, 0.01);
    const Real rhoGH = 1000.0 * 9.81 * 0.4, A = 200.0;
    for (std::size_t k = 0; k < s.fluid.size(); ++k) s.fluid.pressure[k] = rhoGH * (1.0 - s.fluid.position[k][1] / 0.4);
    const auto smooth = runOnce("n { type pressureNoise; H 0.4; }", s, "n");
    ASSERT_EQ(smooth.rows.size(), 1u);
    EXPECT_LT(smooth.rows[0][1], 0.05 * A); // Pa: the edge bias (measured 6.1 Pa, 0.16% of rho g H)
    expectClose(smooth.rows[0][2], smooth.rows[0][1] / rhoGH);
    for (int i = 0; i < 40; ++i) {
        for (int j = 0; j < 40; ++j) s.fluid.pressure[std::size_t(i * 40 + j)] += ((i + j) % 2 ? A : -A);
    }
    const auto checker = runOnce("n { type pressureNoise; H 0.4; }", s, "n");
    EXPECT_GT(checker.rows[0][1], 0.8 * A);
    EXPECT_LT(checker.rows[0][1], 1.2 * A);
}

// ---- reductions from parts (-parallel runs) -------------------------------------------------

namespace {

// Process p's view of s, split at x = cut: its own particles (x < cut for p = 0), then as a
// halo every other particle within `radius` of one of them (DistributedSystem's layout).
FluidSystem<2> processView(const FluidSystem<2>& s, int p, Real cut, Real radius, std::size_t& owned)
{
    auto mine = [&](std::size_t i) { return (s.fluid.position[i][0] < cut) == (p == 0); };
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        if (mine(i)) order.push_back(i);
    }
    owned = order.size();
    for (std::size_t j = 0; j < s.fluid.size(); ++j) {
        bool near = false;
        for (std::size_t k = 0; k < owned && !near; ++k) {
            near = (s.fluid.position[j] - s.fluid.position[order[k]]).norm() <= radius;
        }
        if (!mine(j) && near) order.push_back(j);
    }
    FluidSystem<2> v = s;
    v.fluid.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        v.fluid.position[k] = s.fluid.position[order[k]];
        v.fluid.velocity[k] = s.fluid.velocity[order[k]];
        v.fluid.mass[k] = s.fluid.mass[order[k]];
    }
    return v;
}

TEST(ReducingFunctionObjects, PartsOfTwoProcessesGiveTheWholeSystemsRow)
{
    // A block with a pair of particles straddling the cut ahead of it (each is the other's only
    // neighbour: the pair is the front only if each process sees its partner in the halo), spray
    // beyond it, and a tower at the wall for the column height.
    auto s = block(20, 10, 0.05);
    for (std::size_t k = 0; k < s.fluid.size(); ++k) {
        const auto& x = s.fluid.position[k];
        s.fluid.velocity[k] = sph::Vec<2>(std::sin(7.0 * x[1]), x[0] * x[0]);
    }
    const Real cut = 1.5;
    addParticle(s, cut - 0.03, 0.2);
    addParticle(s, cut + 0.03, 0.2);
    addParticle(s, 2.5, 0.2); // spray
    addParticle(s, 0.025, 0.55);
    addParticle(s, 0.025, 0.59);
    s.time = 0.25;
    s.step = 7;
    const std::string text = "front { type surgeFront; L 0.5; } height { type columnHeight; H 0.5; L 1.0; } "
                             "e { type energy; }";
    const Real radius = 0.13; // 2 h, h = 1.3 dx: the halo's reach, beyond splashDistance 2 dx

    TempDir whole, parts, quietDir;
    auto one = build(text, contextIn(whole));
    for (auto& fo : one) fo->execute(s);
    for (auto& fo : one) fo->flush();

    // The cut must matter: either process alone, without its halo, would lose the pair.
    std::size_t owned0 = 0, owned1 = 0;
    const FluidSystem<2> p0 = processView(s, 0, cut, radius, owned0);
    const FluidSystem<2> p1 = processView(s, 1, cut, radius, owned1);
    ASSERT_GT(p0.fluid.size(), owned0);
    ASSERT_GT(p1.fluid.size(), owned1);
    EXPECT_EQ(owned0 + owned1, s.fluid.size());

    FunctionObjectContext quiet = contextIn(quietDir);
    quiet.writes = false;
    auto other = build(text, quiet); // process 1's copies write nothing
    auto master = build(text, contextIn(parts));
    for (std::size_t k = 0; k < master.size(); ++k) {
        ASSERT_TRUE(master[k]->reduces());
        EXPECT_LE(master[k]->reach(s.dx), radius);
        FunctionObject::Parts a = *master[k]->partsIfDue(p0, owned0);
        const FunctionObject::Parts b = *other[k]->partsIfDue(p1, owned1);
        for (std::size_t i = 0; i < a.sums.size(); ++i) a.sums[i] += b.sums[i];
        for (std::size_t i = 0; i < a.maxima.size(); ++i) a.maxima[i] = std::max(a.maxima[i], b.maxima[i]);
        master[k]->writeTotals(s, a);
        master[k]->flush();
    }
    for (const char* name : {"front", "height", "e"}) {
        const std::string file = std::string(name) + ".dat";
        const DatFile w = readDat(whole.path() / "postProcessing" / name / "0" / file);
        const DatFile p = readDat(parts.path() / "postProcessing" / name / "0" / file);
        ASSERT_EQ(w.rows.size(), 1u);
        ASSERT_EQ(p.rows.size(), 1u);
        for (std::size_t i = 0; i < w.rows[0].size(); ++i) expectClose(p.rows[0][i], w.rows[0][i]);
    }
    // What the cut would lose without the halo: the pair is the front (at cut + 0.03 + dx / 2).
    const DatFile front = readDat(whole.path() / "postProcessing" / "front" / "0" / "front.dat");
    expectClose(front.rows.at(0).at(1), cut + 0.03 + 0.025);
    const DatFile height = readDat(whole.path() / "postProcessing" / "height" / "0" / "height.dat");
    expectClose(height.rows.at(0).at(1), 0.59 + 0.025);
    EXPECT_FALSE(fs::exists(quietDir.path() / "postProcessing"));
}

TEST(ReducingFunctionObjects, AModelThatGathersSaysSoWhenAskedForParts)
{
    TempDir dir;
    auto fos = build("p { type pressureNoise; H 1; }", contextIn(dir));
    ASSERT_EQ(fos.size(), 1u);
    EXPECT_FALSE(fos[0]->reduces());
    EXPECT_THROW(fos[0]->partsIfDue(block(2, 2, 0.1), 4), sph::Error);
}

TEST(ReducingFunctionObjects, OnlyTheFlaggedEntriesAreBuilt)
{
    TempDir dir;
    auto fos = FunctionObject::New(Dictionary::parse("a { type energy; } b { type surgeFront; L 1; } c { type energy; }",
                                                     "system/controlDict"),
                                   contextIn(dir), {false, true, false});
    ASSERT_EQ(fos.size(), 1u);
    EXPECT_EQ(fos[0]->name(), "b");
}

} // namespace
