// generateParticles (system/particleDict): exact counts of the dam-break tank and column, lattice
// spacing exactly dx between every pair of particles, walls outside the box, a hydrostatic state
// consistent with the equation of state, mass, shapes, 1D/3D boxes, overlaps, and errors that
// name the file, the line and the entry.
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/EquationOfState.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

using namespace sph;

namespace {

const char* physicalProperties = R"(
rho0 1000;
mu 0.001;   // a solver's key: the generator must not reject it
equationOfState { type tait; c0 44.3; gamma 7; }
)";

const std::string file = "system/particleDict";

template <int Dim>
FluidSystem<Dim> generate(const std::string& text, const Vec<Dim>& gravity = Vec<Dim>::Zero(),
                          const std::string& props = physicalProperties)
{
    const Dictionary pd = Dictionary::parse(text, file);
    const Dictionary pp = Dictionary::parse(props, "constant/physicalProperties");
    FluidSystem<Dim> system;
    system.gravity = gravity;
    generateParticles<Dim>(pd, pp, system);
    return system;
}

Vec<2> g2() { return Vec<2>(0, -9.81); }

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "<no error>";
}

// 1-based line of the first occurrence of `what` in `text`.
int lineOf(const std::string& text, const std::string& what)
{
    const auto pos = text.find(what);
    EXPECT_NE(pos, std::string::npos) << what;
    int line = 1;
    for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
    return line;
}

// The error of generating `text` in 2D; checks that it names the file and the line of `at`.
std::string error2D(const std::string& text, const std::string& at, const Vec<2>& g = g2())
{
    const std::string e = errorOf([&] { generate<2>(text, g); });
    EXPECT_NE(e.find(file + " line " + std::to_string(lineOf(text, at))), std::string::npos)
        << "expected '" << file << " line " << lineOf(text, at) << "' in: " << e;
    return e;
}

std::string num(double x)
{
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

// The dam break of methods.md §5: tank 3 x 1.5, open top, 3 layers; column 0.5 x 1 at the left.
std::string damBreak(double dx, const std::string& pressure = "hydrostatic; freeSurface 1.0")
{
    return "dimension 2;\n"
           "dx " + num(dx) + ";\n"
           "fluid\n"
           "{\n"
           "    blocks ( { min (0 0); max (0.5 1); } );\n"
           "    velocity (0 0);\n"
           "    pressure " + pressure + ";\n"
           "}\n"
           "walls\n"
           "(\n"
           "    { type box; min (0 0); max (3 1.5); layers 3; open (top); }\n"
           ");\n";
}

// Wall particles of a 2D box of nx x ny spacings, L layers, open top: the bottom strip with
// its corners plus the two side columns up to the top face.
long long openTopWallCount2D(long long nx, long long ny, long long L) { return L * (nx + 2 * L) + 2 * L * ny; }

// Smallest distance between a particle of a and one of b (distinct particles if a is b).
template <int Dim>
double minDistance(const ParticleSet<Dim>& a, const ParticleSet<Dim>& b)
{
    double d = std::numeric_limits<double>::infinity();
    const bool same = &a == &b;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = same ? i + 1 : 0; j < b.size(); ++j) {
            d = std::min(d, (a.position[i] - b.position[j]).norm());
        }
    }
    return d;
}

template <int Dim>
void expectSpacingDx(const FluidSystem<Dim>& s, double dx)
{
    EXPECT_NEAR(minDistance(s.fluid, s.fluid) / dx, 1.0, 1e-12) << "fluid-fluid";
    if (s.wall.size() > 0) {
        EXPECT_NEAR(minDistance(s.fluid, s.wall) / dx, 1.0, 1e-12) << "fluid-wall";
        EXPECT_NEAR(minDistance(s.wall, s.wall) / dx, 1.0, 1e-12) << "wall-wall";
    }
}

} // namespace

// ---- dam break: counts, spacing, walls, state ---------------------------------------------

class DamBreakGeneration : public ::testing::TestWithParam<double> {};

TEST_P(DamBreakGeneration, ExactCounts)
{
    const double dx = GetParam();
    const auto s = generate<2>(damBreak(dx), g2());
    const long long nx = std::llround(3.0 / dx), ny = std::llround(1.5 / dx);
    EXPECT_EQ(s.fluid.size(), std::size_t(std::llround(0.5 / dx) * std::llround(1.0 / dx)));
    EXPECT_EQ(s.wall.size(), std::size_t(openTopWallCount2D(nx, ny, 3)));
    EXPECT_DOUBLE_EQ(s.dx, dx);
    EXPECT_DOUBLE_EQ(s.rho0, 1000.0);
}

INSTANTIATE_TEST_SUITE_P(ParticleGenerator, DamBreakGeneration, ::testing::Values(0.02, 0.01, 0.005));

TEST(ParticleGenerator, DamBreakCountsAreTheBriefsNumbers)
{
    const auto coarse = generate<2>(damBreak(0.02), g2());
    EXPECT_EQ(coarse.fluid.size(), 25u * 50u);
    EXPECT_EQ(coarse.wall.size(), 918u); // 3 (150 + 6) + 2 * 3 * 75
    const auto fine = generate<2>(damBreak(0.01), g2());
    EXPECT_EQ(fine.fluid.size(), 50u * 100u);
    EXPECT_EQ(fine.wall.size(), 1818u); // 3 (300 + 6) + 2 * 3 * 150
}

TEST(ParticleGenerator, LatticeSpacingIsExactlyDx)
{
    for (double dx : {0.02, 0.01}) {
        SCOPED_TRACE("dx " + num(dx));
        expectSpacingDx(generate<2>(damBreak(dx), g2()), dx);
    }
}

TEST(ParticleGenerator, FluidIsDxOverTwoFromTheBlockFacesAndWallsOutsideTheBox)
{
    const double dx = 0.02, L = 3;
    const auto s = generate<2>(damBreak(dx), g2());
    Vec<2> lo = s.fluid.position[0], hi = lo;
    for (const auto& x : s.fluid.position) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    EXPECT_NEAR(lo[0], 0.5 * dx, 1e-12);
    EXPECT_NEAR(lo[1], 0.5 * dx, 1e-12);
    EXPECT_NEAR(hi[0], 0.5 - 0.5 * dx, 1e-12);
    EXPECT_NEAR(hi[1], 1.0 - 0.5 * dx, 1e-12);
    int bottom = 0, left = 0, right = 0;
    for (std::size_t i = 0; i < s.wall.size(); ++i) {
        const Vec<2>& x = s.wall.position[i];
        const bool inside = x[0] > 0 && x[0] < 3 && x[1] > 0 && x[1] < 1.5;
        EXPECT_FALSE(inside) << "wall particle inside the box at " << x.transpose();
        // Within the layers, and none above the open top.
        EXPECT_GE(x[0], -L * dx);
        EXPECT_LE(x[0], 3 + L * dx);
        EXPECT_GE(x[1], -L * dx);
        EXPECT_LT(x[1], 1.5);
        // At least dx/2 outside the box.
        const double out = std::max({-x[0], x[0] - 3, -x[1]});
        EXPECT_GE(out, 0.5 * dx - 1e-12);
        bottom += x[1] < 0;
        left += x[0] < 0 && x[1] > 0;
        right += x[0] > 3 && x[1] > 0;
        EXPECT_DOUBLE_EQ(s.wall.density[i], 1000.0);
        EXPECT_DOUBLE_EQ(s.wall.mass[i], 1000.0 * dx * dx);
        EXPECT_EQ(s.wall.velocity[i], Vec<2>::Zero());
    }
    EXPECT_EQ(bottom, 3 * (150 + 6)); // corners included
    EXPECT_EQ(left, 3 * 75);
    EXPECT_EQ(right, 3 * 75);
}

TEST(ParticleGenerator, HydrostaticStateIsConsistentWithTheEquationOfState)
{
    const double dx = 0.01, rho0 = 1000, g = 9.81;
    const auto s = generate<2>(damBreak(dx), g2());
    const Dictionary pp = Dictionary::parse(physicalProperties, "constant/physicalProperties");
    const auto eos = EquationOfState::New(pp.subDict("equationOfState"), rho0);
    double pMax = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const double y = s.fluid.position[i][1];
        const double p = s.fluid.pressure[i], rho = s.fluid.density[i];
        EXPECT_NEAR(p, rho0 * g * (1.0 - y), 1e-12 * rho0 * g);
        EXPECT_NEAR(eos->pressure(rho), p, 1e-9 * p) << "at y = " << y;
        EXPECT_GT(rho, rho0);
        EXPECT_DOUBLE_EQ(s.fluid.mass[i], rho0 * dx * dx);
        EXPECT_DOUBLE_EQ(s.fluid.volume[i], s.fluid.mass[i] / rho);
        EXPECT_EQ(s.fluid.velocity[i], Vec<2>::Zero());
        EXPECT_EQ(s.fluid.h[i], 0.0); // the solver sets h
        pMax = std::max(pMax, p);
    }
    EXPECT_NEAR(pMax, rho0 * g * (1.0 - 0.5 * dx), 1e-9 * pMax);
    for (std::size_t i = 0; i < s.wall.size(); ++i) EXPECT_DOUBLE_EQ(s.wall.pressure[i], 0.0);
}

TEST(ParticleGenerator, ZeroPressureIsReferenceDensity)
{
    const auto s = generate<2>(damBreak(0.02, "zero"), g2());
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        EXPECT_DOUBLE_EQ(s.fluid.density[i], 1000.0);
        EXPECT_DOUBLE_EQ(s.fluid.pressure[i], 0.0);
    }
}

TEST(ParticleGenerator, HydrostaticAlongAnyGravityAndZeroAboveTheSurface)
{
    // Gravity along -x: the height is x; the free surface is at x = 0.55.
    const std::string text = "dimension 2; dx 0.1;\n"
                             "fluid { blocks ( { min (0 0); max (1 0.2); } ); pressure hydrostatic;"
                             " freeSurface 0.55; }\n";
    const auto s = generate<2>(text, Vec<2>(-2.0, 0.0));
    ASSERT_EQ(s.fluid.size(), 20u);
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const double x = s.fluid.position[i][0];
        EXPECT_NEAR(s.fluid.pressure[i], 1000 * 2.0 * std::max(0.0, 0.55 - x), 1e-9) << x;
    }
}

TEST(ParticleGenerator, TotalFluidMassIsRho0TimesBlockArea)
{
    for (double dx : {0.02, 0.01, 0.005}) {
        const auto s = generate<2>(damBreak(dx), g2());
        double m = 0;
        for (double mi : s.fluid.mass) m += mi;
        EXPECT_NEAR(m, 1000 * 0.5 * 1.0, 1e-12 * 500) << "dx " << dx;
    }
}

TEST(ParticleGenerator, PerBlockVelocityOverridesFluidVelocity)
{
    const auto s = generate<2>("dimension 2; dx 0.1; fluid { velocity (1 2); blocks ("
                               " { min (0 0); max (0.2 0.1); }"
                               " { min (1 0); max (1.1 0.1); velocity (-3 0); } ); }");
    ASSERT_EQ(s.fluid.size(), 3u);
    EXPECT_EQ(s.fluid.velocity[0], Vec<2>(1, 2));
    EXPECT_EQ(s.fluid.velocity[1], Vec<2>(1, 2));
    EXPECT_EQ(s.fluid.velocity[2], Vec<2>(-3, 0));
    EXPECT_EQ(s.wall.size(), 0u);
}

// ---- shapes, other dimensions, overlaps -----------------------------------------------------

TEST(ParticleGenerator, CircleCountIsCloseToItsArea)
{
    const double dx = 0.005, R = 0.1;
    const auto s = generate<2>("dimension 2; dx 0.005; fluid { shapes ( { type circle; "
                               "centre (1.5 1.2); radius 0.1; } ); }");
    const double area = M_PI * R * R / (dx * dx); // 1256.6
    EXPECT_NEAR(double(s.fluid.size()), area, 0.01 * area);
    for (const auto& x : s.fluid.position) EXPECT_LE((x - Vec<2>(1.5, 1.2)).norm(), R + 1e-9);
    expectSpacingDx(s, dx);
    double m = 0;
    for (double mi : s.fluid.mass) m += mi;
    EXPECT_NEAR(m, 1000 * M_PI * R * R, 0.01 * 1000 * M_PI * R * R);
}

TEST(ParticleGenerator, SphereCountIsCloseToItsVolume)
{
    const double dx = 0.01, R = 0.1;
    const auto s = generate<3>("dimension 3; dx 0.01; fluid { shapes ( { type sphere; "
                               "centre (0 0 0); radius 0.1; } ); }");
    const double volume = 4.0 / 3.0 * M_PI * R * R * R / (dx * dx * dx); // 4189
    EXPECT_NEAR(double(s.fluid.size()), volume, 0.02 * volume);
}

TEST(ParticleGenerator, DropAboveThePoolSharesItsLattice)
{
    // A circle centred on a lattice-aligned point lines up with the block and the walls.
    const std::string text = damBreak(0.02, "zero") + "";
    std::string withDrop = text;
    withDrop.replace(withDrop.find("velocity (0 0);"), 15,
                     "velocity (0 0); shapes ( { type circle; centre (1.5 1.2); radius 0.1; "
                     "velocity (0 -1); } );");
    const auto s = generate<2>(withDrop, g2());
    EXPECT_GT(s.fluid.size(), 1250u + 70u);
    expectSpacingDx(s, 0.02);
    int falling = 0;
    for (const auto& v : s.fluid.velocity) falling += v == Vec<2>(0, -1);
    EXPECT_EQ(std::size_t(falling), s.fluid.size() - 1250u);
}

TEST(ParticleGenerator, ThreeDimensionalBox)
{
    // Tank 1 x 0.5 x 0.4 at dx 0.05 (20 x 10 x 8), 2 layers, open top (y max).
    const auto s = generate<3>("dimension 3; dx 0.05;\n"
                               "fluid { blocks ( { min (0 0 0); max (0.5 0.25 0.4); } ); }\n"
                               "walls ( { type box; min (0 0 0); max (1 0.5 0.4); layers 2; "
                               "open (top); } );\n");
    EXPECT_EQ(s.fluid.size(), 10u * 5u * 8u);
    EXPECT_EQ(s.wall.size(), std::size_t((20 + 4) * (10 + 2) * (8 + 4) - 20 * 10 * 8));
    expectSpacingDx(s, 0.05);
    for (const auto& x : s.wall.position) {
        const bool inside = x[0] > 0 && x[0] < 1 && x[1] > 0 && x[1] < 0.5 && x[2] > 0 && x[2] < 0.4;
        EXPECT_FALSE(inside);
        EXPECT_LT(x[1], 0.5);
    }
}

TEST(ParticleGenerator, ClosedBoxAndFaceSynonyms)
{
    const auto closed = generate<2>("dimension 2; dx 0.1; fluid { blocks ( { min (0 0); max (1 1); } ); }"
                                    " walls ( { type box; min (0 0); max (1 1); layers 2; } );");
    EXPECT_EQ(closed.wall.size(), std::size_t(14 * 14 - 10 * 10));
    const auto open = generate<2>("dimension 2; dx 0.1; fluid { blocks ( { min (0 0); max (1 1); } ); }"
                                  " walls ( { type box; min (0 0); max (1 1); layers 2; open (yMax xMin); } );");
    EXPECT_EQ(open.wall.size(), std::size_t(12 * 12 - 10 * 10)); // bottom + right, one corner
    expectSpacingDx(open, 0.1);
}

TEST(ParticleGenerator, OneDimensional)
{
    const auto s = generate<1>("dimension 1; dx 0.1; fluid { blocks ( { min (0); max (1); } ); }"
                               " walls ( { type box; min (0); max (1); layers 3; open (right); } );");
    EXPECT_EQ(s.fluid.size(), 10u);
    ASSERT_EQ(s.wall.size(), 3u);
    for (const auto& x : s.wall.position) EXPECT_LT(x[0], 0.0);
    expectSpacingDx(s, 0.1);
}

TEST(ParticleGenerator, OverlappingBlocksAreFilledOnce)
{
    // Second block half inside the first: 10 x 20 + the 5 x 10 points outside it.
    const auto s = generate<2>("dimension 2; dx 0.05; fluid { blocks ("
                               " { min (0 0); max (0.5 1); } { min (0.25 0); max (0.75 0.5); } ); }");
    EXPECT_EQ(s.fluid.size(), 250u);
    expectSpacingDx(s, 0.05);
    // Two boxes sharing a wall: the shared column is not doubled.
    const auto t = generate<2>("dimension 2; dx 0.1; fluid { blocks ( { min (0 0); max (1 1); } ); }"
                               " walls ( { type box; min (0 0); max (1 1); layers 1; }"
                               " { type box; min (1.1 0); max (2.1 1); layers 1; } );");
    EXPECT_EQ(t.wall.size(), std::size_t(2 * (12 * 12 - 10 * 10) - 12));
    expectSpacingDx(t, 0.1);
}

TEST(ParticleGenerator, AnnotatedCaseDictIsTheDamBreak)
{
    const Dictionary pd = Dictionary::read(SPH_SOURCE_DIR "/etc/caseDicts/particleDict",
                                           "etc/caseDicts/particleDict");
    const Dictionary pp = Dictionary::parse(physicalProperties, "constant/physicalProperties");
    FluidSystem<2> s;
    s.gravity = g2();
    generateParticles<2>(pd, pp, s);
    EXPECT_EQ(s.fluid.size(), 5000u);
    EXPECT_EQ(s.wall.size(), 1818u);
    EXPECT_GT(s.fluid.pressure[0], 0.0);
}

// ---- errors: file, line, entry --------------------------------------------------------------

TEST(ParticleGenerator, BadSpacing)
{
    for (const char* dx : {"0", "-0.01"}) {
        const std::string text = damBreak(0.01).replace(damBreak(0.01).find("dx 0.01"), 7,
                                                        std::string("dx ") + dx);
        const std::string e = error2D(text, "dx ");
        EXPECT_NE(e.find("dx must be positive"), std::string::npos) << e;
        EXPECT_NE(e.find("entry 'dx'"), std::string::npos) << e;
    }
}

TEST(ParticleGenerator, MinNotBelowMax)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid\n{\n    blocks\n    (\n"
                             "        { min (0 1); max (0.5 1); }\n    );\n}\n";
    const std::string e = error2D(text, "max (0.5 1)");
    EXPECT_NE(e.find("max must be greater than min"), std::string::npos) << e;
    EXPECT_NE(e.find("entry 'fluid/blocks/max'"), std::string::npos) << e;
    const std::string w = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } ); }\n"
                          "walls\n(\n    { type box; min (3 0); max (0 1.5); layers 3; }\n);\n";
    EXPECT_NE(error2D(w, "max (0 1.5)").find("walls/max"), std::string::npos);
}

TEST(ParticleGenerator, VectorOfTheWrongDimension)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid\n{\n    blocks ( { min (0 0 0);\n"
                             "max (1 1); } );\n}\n";
    const std::string e = error2D(text, "min (0 0 0)");
    EXPECT_NE(e.find("fluid/blocks/min"), std::string::npos) << e;
    EXPECT_NE(e.find("a vector of 2 numbers"), std::string::npos) << e;
    const std::string g = "dimension 2; dx 0.1;\nfluid { velocity\n(1 2 3); blocks ( { min (0 0); max (1 1); } ); }";
    EXPECT_NE(error2D(g, "(1 2 3)").find("fluid/velocity"), std::string::npos);
}

TEST(ParticleGenerator, DimensionMustMatch)
{
    const std::string text = "dx 0.1;\ndimension 3;\nfluid { blocks ( { min (0 0); max (1 1); } ); }";
    const std::string e = error2D(text, "dimension 3");
    EXPECT_NE(e.find("does not match the 2D"), std::string::npos) << e;
}

TEST(ParticleGenerator, LayersAtLeastOne)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } ); }\n"
                             "walls\n(\n    {\n        type box; min (0 0); max (3 1.5);\n"
                             "        layers 0;\n    }\n);\n";
    const std::string e = error2D(text, "layers 0");
    EXPECT_NE(e.find("layers must be at least 1"), std::string::npos) << e;
    EXPECT_NE(e.find("entry 'walls/layers'"), std::string::npos) << e;
}

TEST(ParticleGenerator, UnknownTypesAndFacesListTheValidChoices)
{
    const std::string shape = "dimension 2;\ndx 0.1;\nfluid\n{\n    shapes\n    (\n"
                              "        { type circel; centre (0 0); radius 1; }\n    );\n}\n";
    std::string e = error2D(shape, "type circel");
    EXPECT_NE(e.find("Unknown type 'circel'"), std::string::npos) << e;
    EXPECT_NE(e.find("valid: circle sphere"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'circle'"), std::string::npos) << e;

    const std::string wall = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } ); }\n"
                             "walls (\n { type tank; min (0 0); max (1 1); layers 1; } );";
    e = error2D(wall, "type tank");
    EXPECT_NE(e.find("Unknown type 'tank'"), std::string::npos) << e;
    EXPECT_NE(e.find("valid: box"), std::string::npos) << e;

    const std::string face = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } ); }\n"
                             "walls (\n { type box; min (0 0); max (1 1); layers 1;\n open (tpo); } );";
    e = error2D(face, "open (tpo)");
    EXPECT_NE(e.find("Unknown face 'tpo'"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'top'"), std::string::npos) << e;
    // front/back exist in 3D only.
    std::string front = face;
    front.replace(front.find("tpo"), 3, "front");
    EXPECT_NE(error2D(front, "open (front)").find("Unknown face 'front'"), std::string::npos);
}

TEST(ParticleGenerator, NoFluid)
{
    const std::string empty = "dimension 2;\ndx 0.1;\n\nfluid\n{\n    velocity (0 0);\n}\n";
    std::string e = error2D(empty, "fluid");
    EXPECT_NE(e.find("No fluid"), std::string::npos) << e;
    const std::string emptyList = "dimension 2;\ndx 0.1;\n\nfluid\n{\n    blocks ( );\n}\n";
    e = error2D(emptyList, "fluid");
    EXPECT_NE(e.find("No fluid particles"), std::string::npos) << e;
    e = errorOf([] { generate<2>("dimension 2; dx 0.1;"); });
    EXPECT_NE(e.find("Missing sub-dictionary 'fluid'"), std::string::npos) << e;
    EXPECT_NE(e.find(file), std::string::npos) << e;
    // A block or a shape too small for one particle is an error too.
    const std::string tiny = "dimension 2;\ndx 0.1;\nfluid { shapes (\n { type circle; centre (0.05 0.05); radius 0.01; } ); }";
    EXPECT_NE(error2D(tiny, "radius 0.01").find("holds no particle"), std::string::npos);
}

TEST(ParticleGenerator, MisspeltKeywordsAreErrors)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid\n{\n    blocks ( { min (0 0); max (1 1); } );\n"
                             "    velocty (0 0);\n}\n";
    std::string e = error2D(text, "velocty");
    EXPECT_NE(e.find("Unknown keyword 'velocty'"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'velocity'"), std::string::npos) << e;
    const std::string block = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0);\n max (1 1); velocty (1 0); } ); }";
    e = error2D(block, "velocty");
    EXPECT_NE(e.find("did you mean 'velocity'"), std::string::npos) << e;
    const std::string top = "dimension 2;\ndx 0.1;\nwall ( );\nfluid { blocks ( { min (0 0); max (1 1); } ); }";
    e = error2D(top, "wall (");
    EXPECT_NE(e.find("did you mean 'walls'"), std::string::npos) << e;
}

TEST(ParticleGenerator, FluidInsideTheWallLayers)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid\n{\n    blocks\n    (\n"
                             "        { min (-0.2 0); max (0.5 1); }\n    );\n}\n"
                             "walls\n(\n    { type box; min (0 0); max (3 1.5); layers 3; open (top); }\n);\n";
    const std::string e = error2D(text, "{ min (-0.2 0)");
    EXPECT_NE(e.find("inside the wall layers"), std::string::npos) << e;
    EXPECT_NE(e.find("line " + std::to_string(lineOf(text, "{ type box"))), std::string::npos) << e;
}

TEST(ParticleGenerator, LatticesThatDoNotLineUp)
{
    // A block shifted by -0.3 dx: its first column is 0.7 dx from the left wall layer.
    const std::string text = "dimension 2;\ndx 0.1;\nfluid\n{\n    blocks\n    (\n"
                             "        { min (-0.03 0); max (0.47 1); }\n    );\n}\n"
                             "walls ( { type box; min (0 0); max (3 1.5); layers 3; open (top); } );\n";
    std::string e = error2D(text, "{ min (-0.03 0)");
    EXPECT_NE(e.find("Particles closer than dx"), std::string::npos) << e;
    EXPECT_NE(e.find("wall box"), std::string::npos) << e;
    // Two overlapping blocks on different lattices.
    const std::string blocks = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); }\n"
                               "{ min (0.55 0.5); max (1.5 1.5); } ); }";
    e = error2D(blocks, "{ min (0.55");
    EXPECT_NE(e.find("Particles closer than dx"), std::string::npos) << e;
    EXPECT_NE(e.find("fluid block at " + file + " line 3"), std::string::npos) << e;
}

TEST(ParticleGenerator, BoxMustBeAWholeNumberOfDx)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } ); }\n"
                             "walls ( { type box; min (0 0);\n max (3.05 1.5); layers 3; } );\n";
    const std::string e = error2D(text, "max (3.05");
    EXPECT_NE(e.find("not a whole number"), std::string::npos) << e;
}

TEST(ParticleGenerator, HydrostaticNeedsGravityAndFreeSurface)
{
    const std::string text = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } );\n"
                             "pressure hydrostatic;\n freeSurface 1; }";
    std::string e = error2D(text, "pressure hydrostatic", Vec<2>::Zero());
    EXPECT_NE(e.find("needs gravity"), std::string::npos) << e;
    const std::string noSurface = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } );\n"
                                  "pressure hydrostatic; }";
    e = error2D(noSurface, "pressure hydrostatic");
    EXPECT_NE(e.find("needs freeSurface"), std::string::npos) << e;
    const std::string stray = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } );\n"
                              "freeSurface 1; }";
    e = error2D(stray, "freeSurface 1");
    EXPECT_NE(e.find("only used with pressure hydrostatic"), std::string::npos) << e;
    const std::string badChoice = "dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } );\n"
                                  "pressure hydrostatc; }";
    e = error2D(badChoice, "pressure hydrostatc");
    EXPECT_NE(e.find("did you mean 'hydrostatic'"), std::string::npos) << e;
}

// Initial disorder: each component moved by at most jitter dx, reproducible for a seed, other
// seeds give other particles, the mean displacement is about 0 and its spread jitter dx / sqrt(3).
TEST(ParticleGenerator, JitterIsBoundedSeededAndUnbiased)
{
    const double dx = 0.02;
    auto text = [&](const std::string& extra) {
        return "dimension 2; dx " + num(dx) + "; fluid { blocks ( { min (0 0); max (1 1); } ); " + extra + " }";
    };
    const auto lattice = generate<2>(text(""));
    const auto a = generate<2>(text("jitter 0.3; seed 5;"));
    const auto b = generate<2>(text("jitter 0.3; seed 5;"));
    const auto c = generate<2>(text("jitter 0.3; seed 6;"));
    ASSERT_EQ(a.fluid.size(), lattice.fluid.size());
    double worst = 0.0, mean = 0.0, square = 0.0, differ = 0.0;
    for (std::size_t i = 0; i < a.fluid.size(); ++i) {
        const Vec<2> d = a.fluid.position[i] - lattice.fluid.position[i];
        worst = std::max(worst, d.cwiseAbs().maxCoeff());
        mean += d.sum();
        square += d.squaredNorm();
        EXPECT_EQ(a.fluid.position[i], b.fluid.position[i]);
        differ = std::max(differ, (a.fluid.position[i] - c.fluid.position[i]).norm());
    }
    const double n = 2.0 * double(a.fluid.size());
    EXPECT_LE(worst, 0.3 * dx);
    EXPECT_GT(worst, 0.25 * dx);
    EXPECT_NEAR(mean / n, 0.0, 0.02 * dx);
    EXPECT_NEAR(std::sqrt(square / n), 0.3 * dx / std::sqrt(3.0), 0.01 * dx);
    EXPECT_GT(differ, 0.1 * dx);
    EXPECT_NE(error2D(text("jitter 0.6;"), "jitter").find("jitter must be in [0, 0.4]"), std::string::npos);
}
