// Initial fields from formulas in system/particleDict (ParticleGenerator.hpp, Expression.hpp):
//  - a velocity formula is evaluated at each particle's final position (jittered, wrapped);
//  - a block's own velocity overrides the fluid's, numbers stay bit-identical;
//  - a pressure formula sets the gauge pressure and, through the inverse equation of state, the
//    density, so that p(rho) reproduces it;
//  - a bad formula names the file, the line, the entry and the position in the formula.
#include "sph/core/Error.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/EquationOfState.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace sph;

namespace {

const char* properties = "rho0 1000; equationOfState { type tait; c0 10; gamma 7; backgroundPressure 100; }\n";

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

const Real pi = std::acos(-1.0);

TEST(InitialFields, VelocityFormulaAtTheFinalPositions)
{
    const FluidSystem<2> s = generate("dimension 2;\ndx 0.05;\nperiodic (x y);\ndomain { min (0 0); max (1 1); }\n"
                                      "fluid\n{\n    blocks ( { min (0 0); max (1 1); } );\n    jitter 0.2;\n"
                                      "    velocity (\"sin(2*pi*x)*cos(2*pi*y)\" \"-cos(2*pi*x)*sin(2*pi*y)\");\n}\n");
    ASSERT_EQ(s.fluid.size(), 400u);
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const Vec<2>& x = s.fluid.position[i];
        EXPECT_NEAR(s.fluid.velocity[i][0], std::sin(2 * pi * x[0]) * std::cos(2 * pi * x[1]), 1e-14);
        EXPECT_NEAR(s.fluid.velocity[i][1], -std::cos(2 * pi * x[0]) * std::sin(2 * pi * x[1]), 1e-14);
    }
}

TEST(InitialFields, BlockVelocityOverridesAndNumbersAreExact)
{
    const FluidSystem<2> s = generate("dimension 2;\ndx 0.1;\n"
                                      "fluid { velocity (0.1 0.3);\n"
                                      "  blocks ( { min (0 0); max (1 1); } { min (2 0); max (3 1); velocity (\"x*y\" 7); } ); }\n");
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const Vec<2>& x = s.fluid.position[i];
        if (x[0] < 1.5) {
            EXPECT_EQ(s.fluid.velocity[i], Vec<2>(0.1, 0.3)); // bit for bit what get<Vec> reads
        } else {
            EXPECT_NEAR(s.fluid.velocity[i][0], x[0] * x[1], 1e-15);
            EXPECT_EQ(s.fluid.velocity[i][1], 7.0);
        }
    }
}

TEST(InitialFields, PressureFormulaSetsPressureAndDensity)
{
    const FluidSystem<2> s = generate("dimension 2;\ndx 0.1;\n"
                                      "fluid { blocks ( { min (0 0); max (1 1); } ); pressure \"250*(cos(4*pi*x) + cos(4*pi*y))\"; }\n");
    const auto eos = EquationOfState::New(
        Dictionary::parse(properties, "constant/physicalProperties").subDict("equationOfState"), 1000.0);
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const Vec<2>& x = s.fluid.position[i];
        const Real p = 100.0 + 250.0 * (std::cos(4 * pi * x[0]) + std::cos(4 * pi * x[1]));
        EXPECT_NEAR(s.fluid.pressure[i], p, 1e-10);
        EXPECT_NEAR(eos->pressure(s.fluid.density[i]), p, 1e-8);
        EXPECT_NEAR(s.fluid.volume[i], s.fluid.mass[i] / s.fluid.density[i], 1e-18);
    }
}

TEST(InitialFields, BadFormulaNamesFileLineEntryAndPosition)
{
    const std::string unknownVariable = errorOf("dimension 2;\ndx 0.1;\nfluid\n{\n    blocks ( { min (0 0); max (1 1); } );\n"
                                                "    velocity (\"sin(2*pi*q)\" 0);\n}\n");
    EXPECT_NE(unknownVariable.find("'q'"), std::string::npos) << unknownVariable;
    EXPECT_NE(unknownVariable.find("system/particleDict line 6"), std::string::npos) << unknownVariable;
    EXPECT_NE(unknownVariable.find("fluid/velocity"), std::string::npos) << unknownVariable;
    EXPECT_NE(unknownVariable.find("character 10"), std::string::npos) << unknownVariable;

    const std::string unknownFunction = errorOf("dimension 2;\ndx 0.1;\nfluid\n{\n    blocks ( { min (0 0); max (1 1); } );\n"
                                                "    pressure \"1000*sinn(x)\";\n}\n");
    EXPECT_NE(unknownFunction.find("sinn"), std::string::npos) << unknownFunction;
    EXPECT_NE(unknownFunction.find("line 6"), std::string::npos) << unknownFunction;
    EXPECT_NE(unknownFunction.find("fluid/pressure"), std::string::npos) << unknownFunction;

    // A word that is neither a choice nor a formula.
    const std::string word = errorOf("dimension 2;\ndx 0.1;\nfluid { blocks ( { min (0 0); max (1 1); } ); pressure hydrostatik; }\n");
    EXPECT_NE(word.find("hydrostatic"), std::string::npos) << word;
}

} // namespace
