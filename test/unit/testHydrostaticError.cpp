// Function object hydrostaticError on a hand-made lattice column: exact hydrostatic pressure
// gives zero error, one perturbed particle gives exactly its perturbation over rho0 g H, the
// free-surface band is left out, p0 is the equation of state's background pressure, the height
// is measured along -g, and bad input is an error naming the file, the line and the entry.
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

constexpr Real rho0 = 1000.0, g = 9.81, dx = 0.02;
constexpr int nx = 10, ny = 25;                 // the column: 0.2 m wide, H = 0.5 m
constexpr Real H = ny * dx, rhoGH = rho0 * g * H;

// A case folder with constant/physicalProperties (the function object reads p0 = p(rho0) there).
class TempCase {
public:
    explicit TempCase(Real backgroundPressure = 0.0, bool withProperties = true)
    {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        path_ = fs::temp_directory_path()
              / ("sphHydroFO-" + std::to_string(::getpid()) + "-" + std::to_string(stamp) + "-"
                 + std::to_string(counter++));
        fs::create_directories(path_ / "constant");
        if (withProperties) {
            std::ofstream(path_ / "constant" / "physicalProperties")
                << "rho0 1000;\nmu 0.001;\nequationOfState { type tait; c0 22.1; gamma 7; backgroundPressure "
                << backgroundPressure << "; }\n";
        }
    }
    ~TempCase()
    {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    FunctionObjectContext context() const
    {
        FunctionObjectContext c;
        c.caseRoot = path_;
        return c;
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

// The rows of postProcessing/<name>/0/<name>.dat: time maxError rmsError particles.
std::vector<std::vector<Real>> readRows(const fs::path& file)
{
    std::ifstream in(file);
    EXPECT_TRUE(in.good()) << file;
    std::vector<std::vector<Real>> rows;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        std::vector<Real> row;
        for (std::string w; words >> w;) row.push_back(std::strtod(w.c_str(), nullptr));
        rows.push_back(row);
    }
    return rows;
}

// nx x ny particles at (i + 1/2, j + 1/2) dx, at rest, p = p0 + rho0 g (H - y) exactly.
FluidSystem<2> column(Real p0 = 0.0)
{
    FluidSystem<2> s;
    s.dx = dx;
    s.rho0 = rho0;
    s.gravity = sph::Vec<2>(0.0, -g);
    s.fluid.resize(std::size_t(nx * ny));
    std::size_t k = 0;
    for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < ny; ++j, ++k) {
            s.fluid.position[k] = sph::Vec<2>((i + 0.5) * dx, (j + 0.5) * dx);
            s.fluid.mass[k] = rho0 * dx * dx;
            s.fluid.density[k] = rho0;
            s.fluid.pressure[k] = p0 + rho0 * g * (H - s.fluid.position[k][1]);
        }
    }
    return s;
}

std::vector<std::unique_ptr<FunctionObject>> build(const std::string& text, const TempCase& c)
{
    return FunctionObject::New(Dictionary::parse(text, "system/controlDict"), c.context());
}

// One row of s from `text` (a function object named h), as {maxError, rmsError, particles}.
std::vector<Real> errorRow(const FluidSystem<2>& s, const std::string& text = "h { type hydrostaticError; freeSurface 0.5; }",
                           Real backgroundPressure = 0.0)
{
    TempCase c(backgroundPressure);
    auto fos = build(text, c);
    EXPECT_EQ(fos.size(), 1u);
    fos.at(0)->execute(s);
    fos.at(0)->flush();
    const auto rows = readRows(c.path() / "postProcessing/h/0/h.dat");
    EXPECT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows.at(0).size(), 4u);
    return {rows.at(0).at(1), rows.at(0).at(2), rows.at(0).at(3)};
}

// Index of the particle (i, j) of the column.
std::size_t at(int i, int j) { return std::size_t(i * ny + j); }

std::string errorOf(const std::string& text, const TempCase& c)
{
    try {
        build(text, c);
    } catch (const sph::Error& e) {
        return e.what();
    }
    return "no error";
}

} // namespace

TEST(HydrostaticError, ExactHydrostaticPressureHasZeroError)
{
    const auto r = errorRow(column());
    EXPECT_LE(r[0], 1e-12);
    EXPECT_LE(r[1], 1e-12);
    // Default band 3 dx: the particles at y <= H - 3 dx, rows j = 0 .. ny - 4.
    EXPECT_EQ(r[2], Real(nx * (ny - 3)));
}

TEST(HydrostaticError, OnePerturbedParticleGivesItsPerturbationOverRhoGH)
{
    auto s = column();
    const Real dp = 123.456; // Pa
    s.fluid.pressure[at(3, 5)] -= dp;
    const auto r = errorRow(s);
    const Real n = nx * (ny - 3);
    EXPECT_NEAR(r[0], dp / rhoGH, 1e-11 * dp / rhoGH); // 12 significant digits in the file
    EXPECT_NEAR(r[1], dp / rhoGH / std::sqrt(n), 1e-11 * dp / rhoGH);
    EXPECT_EQ(r[2], n);
}

TEST(HydrostaticError, ParticlesInTheBandAreLeftOut)
{
    auto s = column();
    // Row j = ny - 3 (y = H - 2.5 dx) is in the default band of 3 dx; a huge error there is not seen.
    s.fluid.pressure[at(0, ny - 3)] += 1e6;
    s.fluid.pressure[at(4, ny - 1)] = -1e6;
    const auto r = errorRow(s);
    EXPECT_LE(r[0], 1e-12);
    EXPECT_EQ(r[2], Real(nx * (ny - 3)));
    // A band of 0.04 m = 2 dx takes row ny - 3 in.
    const auto narrow = errorRow(s, "h { type hydrostaticError; freeSurface 0.5; band 0.04; }");
    EXPECT_EQ(narrow[2], Real(nx * (ny - 2)));
    EXPECT_NEAR(narrow[0], 1e6 / rhoGH, 1e-11 * 1e6 / rhoGH);
}

TEST(HydrostaticError, ReferenceIsTheBackgroundPressureOfTheEquationOfState)
{
    const Real pb = 5000.0;
    const auto withP0 = errorRow(column(pb), "h { type hydrostaticError; freeSurface 0.5; }", pb);
    EXPECT_LE(withP0[0], 1e-12);
    // Without p0 in the particles' pressure, every particle is pb / (rho0 g H) off.
    const auto without = errorRow(column(0.0), "h { type hydrostaticError; freeSurface 0.5; }", pb);
    EXPECT_NEAR(without[0], pb / rhoGH, 1e-11 * pb / rhoGH);
    EXPECT_NEAR(without[1], pb / rhoGH, 1e-11 * pb / rhoGH);
}

TEST(HydrostaticError, HeightIsMeasuredAlongMinusGravity)
{
    // The same column lying on its side: gravity along -x, the free surface at x = H.
    auto s = column();
    s.gravity = sph::Vec<2>(-g, 0.0);
    for (std::size_t k = 0; k < s.fluid.size(); ++k) {
        s.fluid.position[k] = sph::Vec<2>(s.fluid.position[k][1], s.fluid.position[k][0]);
    }
    const auto r = errorRow(s);
    EXPECT_LE(r[0], 1e-12);
    EXPECT_EQ(r[2], Real(nx * (ny - 3)));
}

TEST(HydrostaticError, NoParticleBelowTheBandGivesNaNAndZeroCount)
{
    auto s = column();
    s.fluid.resize(0);
    const auto r = errorRow(s);
    EXPECT_TRUE(std::isnan(r[0]));
    EXPECT_TRUE(std::isnan(r[1]));
    EXPECT_EQ(r[2], 0.0);
}

TEST(HydrostaticError, BadEntriesAreErrorsNamingFileLineAndEntry)
{
    TempCase c;
    const std::string missing = errorOf("h { type hydrostaticError; }", c);
    EXPECT_NE(missing.find("'freeSurface'"), std::string::npos) << missing;
    const std::string negative = errorOf("h\n{\n    type hydrostaticError;\n    freeSurface -0.5;\n}\n", c);
    EXPECT_NE(negative.find("freeSurface"), std::string::npos) << negative;
    EXPECT_NE(negative.find("must be positive"), std::string::npos) << negative;
    EXPECT_NE(negative.find("system/controlDict line 4"), std::string::npos) << negative;
    // band is a length in m: `band 3;` in a 0.5 m column would leave nothing, so it is an error.
    const std::string band = errorOf("h\n{\n    type hydrostaticError;\n    freeSurface 0.5;\n    band 3;\n}\n", c);
    EXPECT_NE(band.find("band must be in (0, freeSurface)"), std::string::npos) << band;
    EXPECT_NE(band.find("system/controlDict line 5, entry 'h/band'"), std::string::npos) << band;
    const std::string zero = errorOf("h { type hydrostaticError; freeSurface 0.5; band 0; }", c);
    EXPECT_NE(zero.find("band must be in"), std::string::npos) << zero;
    const std::string typo = errorOf("h\n{\n    type hydrostaticError;\n    freeSurface 0.5;\n    bnad 0.05;\n}\n", c);
    EXPECT_NE(typo.find("Unknown keyword 'bnad'"), std::string::npos) << typo;
    EXPECT_NE(typo.find("system/controlDict line 5"), std::string::npos) << typo;
    EXPECT_NE(typo.find("did you mean 'band'"), std::string::npos) << typo;
    // None of these created a file.
    EXPECT_FALSE(fs::exists(c.path() / "postProcessing"));
}

TEST(HydrostaticError, MissingEquationOfStateOrGravityIsAnError)
{
    TempCase noProperties(0.0, false);
    const std::string msg = errorOf("h { type hydrostaticError; freeSurface 0.5; }", noProperties);
    EXPECT_NE(msg.find("constant/physicalProperties"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'h'"), std::string::npos) << msg;

    TempCase c;
    auto fos = build("h { type hydrostaticError; freeSurface 0.5; }", c);
    auto s = column();
    s.gravity = sph::Vec<2>::Zero();
    try {
        fos.at(0)->execute(s);
        FAIL() << "no error";
    } catch (const sph::Error& e) {
        EXPECT_NE(std::string(e.what()).find("needs gravity"), std::string::npos) << e.what();
    }
    // The default band of 3 dx must leave particles below it.
    s = column();
    s.dx = 0.2;
    EXPECT_THROW(fos.at(0)->execute(s), sph::Error);
}
