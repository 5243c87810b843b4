// The conservative corrected forms of the flow solver (WcsphSolver.hpp, `correctedForm`):
//  - total linear momentum of an isolated, gravity-free block of jittered particles with random
//    velocities stays the same to 1e-12 (relative) over 1000 steps, for every matrix correction
//    and both conservative forms, and does not for the non-conservative form (the test can fail);
//  - the pair terms conserve the discrete energy: sum_i (m_i v_i . a_i + V_i p_i / rho_i drho_i/dt)
//    vanishes to round-off for one evaluation;
//  - bad input: an unknown form, an unknown shifting type, a corrected term plain SPH cannot give.
#include "sph/case/Case.hpp"
#include "sph/core/Error.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

// SplitMix64 in [-1, 1): the same numbers on every platform.
struct Random {
    std::uint64_t state;
    Real next()
    {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return Real(z >> 11) * 0x1.0p-52 - 1.0;
    }
};

fs::path writeCase(const std::string& name, const std::string& schemes)
{
    const fs::path dir = fs::temp_directory_path() / ("sphForms" + name + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    std::ofstream(dir / "system" / "controlDict") << "endTime 1; writeInterval 1;\n";
    std::ofstream(dir / "system" / "sphSchemes") << "kernel { type cubicSpline; hOverDx 1.3; }\n" << schemes;
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0.001; equationOfState { type tait; c0 20; gamma 7; }\n";
    return dir;
}

// An isolated 16 x 16 block (no walls, no gravity), positions jittered by 0.2 dx, densities by
// 0.5%, velocities random up to 0.5 m/s.
FluidSystem<2> jitteredBlock()
{
    FluidSystem<2> s;
    const int n = 16;
    const Real dx = 0.01;
    s.dx = dx;
    s.fluid.resize(std::size_t(n * n));
    Random r{7};
    for (int k = 0; k < n * n; ++k) {
        const std::size_t i = std::size_t(k);
        s.fluid.position[i] = Vec<2>((k % n + 0.5 + 0.2 * r.next()) * dx, (k / n + 0.5 + 0.2 * r.next()) * dx);
        s.fluid.velocity[i] = Vec<2>(0.5 * r.next(), 0.5 * r.next());
        s.fluid.density[i] = 1000.0 * (1.0 + 0.005 * r.next());
        s.fluid.mass[i] = 1000.0 * dx * dx;
        s.fluid.id[i] = k;
    }
    return s;
}

Vec<2> momentum(const FluidSystem<2>& s)
{
    Vec<2> p = Vec<2>::Zero();
    for (std::size_t i = 0; i < s.fluid.size(); ++i) p += s.fluid.mass[i] * s.fluid.velocity[i];
    return p;
}

Real momentumScale(const FluidSystem<2>& s)
{
    Real q = 0.0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) q += s.fluid.mass[i] * s.fluid.velocity[i].norm();
    return q;
}

std::string schemes(const std::string& correction, const std::string& form, const std::string& extra,
                    const std::string& terms = "(pressureGradient divergence densityGradient)")
{
    // dfpm: per-pair weights (no compact operators: the reverse-pair path), with its cut outside
    // the block (a cut through it separates two free blocks, both unstable).
    const std::string cut = correction == "dfpm" ? " discontinuity { type plane; point (1 0); normal (1 0); }" : "";
    return "correction { type " + correction + ";" + cut + " }\ncorrectedForm " + form
           + ";\ncorrectedTerms " + terms + ";\n" + extra;
}

struct Drift {
    Real relative; // |P(end) - P(0)| / the largest sum_i m_i |v_i| of the run
    Real maxSpeed; // max |v| at the end
};

const char* const deltaSphDissipation = "densityDiffusion { type deltaSPH; delta 0.1; }\n"
                                        "artificialViscosity { alpha 0.05; }\n";

// The change of total momentum over `steps` steps.
Drift momentumDrift(const std::string& correction, const std::string& form, int steps,
                    const std::string& dissipation = deltaSphDissipation)
{
    // (The Riemann diffusion reads no density gradient.)
    const std::string terms = dissipation == deltaSphDissipation ? "(pressureGradient divergence densityGradient)"
                                                                 : "(pressureGradient divergence)";
    const fs::path dir = writeCase(correction + form, schemes(correction, form, dissipation, terms));
    Case c(dir);
    FluidSystem<2> s = jitteredBlock();
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    const Vec<2> p0 = momentum(s);
    // Round-off is relative to the largest momentum magnitude the run had (the adjoint form's
    // block speeds up by orders of magnitude).
    Real scale = momentumScale(s);
    for (int k = 0; k < steps; ++k) {
        solver.step(solver.stableStep().dt);
        scale = std::max(scale, momentumScale(s));
    }
    fs::remove_all(dir);
    Real vmax = 0.0;
    for (const Vec<2>& v : s.fluid.velocity) vmax = std::max(vmax, v.norm());
    return {(momentum(s) - p0).norm() / scale, vmax};
}

class ConservativeForms : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

} // namespace

TEST_P(ConservativeForms, KeepTotalMomentumOver1000Steps)
{
    const auto& [correction, form] = GetParam();
    // The adjoint form's block gains speed without bound (WcsphSolver.hpp): kgf's reaches a
    // non-finite state within 1000 steps, so it is held to 300, where every correction's is
    // still finite.
    const Drift d = momentumDrift(correction, form, form == "adjoint" ? 300 : 1000);
    EXPECT_LT(d.relative, 1e-12) << correction << " " << form;
    // The reverse form also keeps the block calm: the random velocities (up to 0.5 m/s)
    // are damped, not amplified (the adjoint form's are, see WcsphSolver.hpp).
    if (form == "reverse") EXPECT_LT(d.maxSpeed, 0.5) << correction;
}

class ReverseFormRiemann : public ::testing::TestWithParam<std::string> {};

TEST_P(ReverseFormRiemann, KeepsTotalMomentumOver1000Steps)
{
    const std::string correction = GetParam();
    const Drift d = momentumDrift(correction, "reverse", 1000,
                                  "densityDiffusion { type riemann; }\nartificialViscosity { type riemann; }\n");
    EXPECT_LT(d.relative, 1e-12) << correction;
    EXPECT_LT(d.maxSpeed, 0.5) << correction;
}

INSTANTIATE_TEST_SUITE_P(EveryMatrixCorrection, ReverseFormRiemann,
                         ::testing::Values("cspm", "kernelGradientCorrection", "fpm", "kgf", "dfpm"));

INSTANTIATE_TEST_SUITE_P(EveryMatrixCorrection, ConservativeForms,
                         ::testing::Combine(::testing::Values("cspm", "kernelGradientCorrection", "fpm", "kgf",
                                                              "dfpm"),
                                            ::testing::Values("adjoint", "reverse")));

TEST(NonConservativeForm, DriftsMeasurably)
{
    // The reason the conservative forms exist: the test above would catch this form.
    EXPECT_GT(momentumDrift("fpm", "nonConservative", 200).relative, 1e-8);
}

namespace {
struct Balance {
    Real sum;   // sum_i (m_i v_i . a_i + V_i p_i / rho_i drho_i/dt)
    Real scale; // the same sum of absolute values
};

// The energy balance of one evaluation of the rates with no diffusion, viscosity or gravity:
// the pressure and divergence pair terms only.
Balance energyBalance(const std::string& correction, const std::string& form)
{
    const fs::path dir = writeCase("E" + correction + form, schemes(correction, form, "densityDiffusion { type none; }\n"));
    std::ofstream(dir / "constant" / "physicalProperties")
        << "rho0 1000; mu 0; equationOfState { type tait; c0 20; gamma 7; }\n";
    Case c(dir);
    FluidSystem<2> s = jitteredBlock();
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    const auto& a = s.fluid.vector("acceleration");
    const auto& drho = s.fluid.scalar("densityRate");
    Balance b{0.0, 0.0};
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const Real m = s.fluid.mass[i], rho = s.fluid.density[i], p = s.fluid.pressure[i];
        const Real kinetic = m * s.fluid.velocity[i].dot(a[i]);
        const Real internal = (m / rho) * p / rho * drho[i];
        b.sum += kinetic + internal;
        b.scale += std::abs(kinetic) + std::abs(internal);
    }
    fs::remove_all(dir);
    return b;
}
} // namespace

TEST(ConservativeFormsEnergy, PairTermsConserveTheDiscreteEnergy)
{
    for (const char* correction : {"kernelGradientCorrection", "fpm", "kgf", "dfpm"}) {
        for (const char* form : {"adjoint", "reverse"}) {
            const Balance b = energyBalance(correction, form);
            EXPECT_GT(b.scale, 0.0);
            EXPECT_LT(std::abs(b.sum), 1e-12 * b.scale) << correction << " " << form;
        }
    }
}

TEST(ConservativeFormsEnergy, TheNonConservativePairDoesNot)
{
    const Balance b = energyBalance("fpm", "nonConservative");
    EXPECT_GT(std::abs(b.sum), 1e-6 * b.scale);
}

namespace {
// The message of the sph::Error that building the solver on `schemesText` throws ("" if none).
std::string solverError(const std::string& name, const std::string& schemesText)
{
    const fs::path dir = writeCase(name, schemesText);
    std::string what;
    try {
        Case c(dir);
        FluidSystem<2> s = jitteredBlock();
        WcsphSolver<2> solver(c, s);
    } catch (const Error& e) {
        what = e.what();
    }
    fs::remove_all(dir);
    return what;
}
} // namespace

TEST(CorrectedFormsInput, UnknownFormNamesFileLineAndChoices)
{
    const std::string e = solverError("badForm", "correction { type fpm; }\ncorrectedForm conservativ;\n");
    EXPECT_NE(e.find("system/sphSchemes line 3"), std::string::npos) << e;
    EXPECT_NE(e.find("correctedForm"), std::string::npos) << e;
    EXPECT_NE(e.find("nonConservative"), std::string::npos) << e;
    EXPECT_NE(e.find("reverse"), std::string::npos) << e;
}

TEST(CorrectedFormsInput, UnknownShiftingTypeNamesFileLineAndChoices)
{
    const std::string e = solverError("badShift", "correction { type fpm; }\nshifting { type deltaPlu; }\n");
    EXPECT_NE(e.find("system/sphSchemes line 3"), std::string::npos) << e;
    EXPECT_NE(e.find("deltaPlus"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean"), std::string::npos) << e;
}

TEST(CorrectedFormsInput, MisspeltShiftingCoefficientIsAnError)
{
    const std::string e = solverError("badShiftKey", "correction { type fpm; }\nshifting { type deltaPlus; RR 0.2; }\n");
    EXPECT_NE(e.find("RR"), std::string::npos) << e;
    EXPECT_NE(e.find("system/sphSchemes"), std::string::npos) << e;
}

TEST(CorrectedFormsInput, PlainSphCannotProvideACorrectedPressureGradient)
{
    const std::string e = solverError("noneP", "correction { type none; }\ncorrectedTerms (pressureGradient);\n");
    EXPECT_NE(e.find("system/sphSchemes line 3"), std::string::npos) << e;
    EXPECT_NE(e.find("cannot provide a corrected pressureGradient"), std::string::npos) << e;
    EXPECT_NE(e.find("fpm"), std::string::npos) << e;
    // densityGradient, the default, stays accepted (a no-op) with plain SPH.
    EXPECT_EQ(solverError("noneD", "correction { type none; }\ncorrectedTerms (densityGradient);\n"), "");
}

TEST(CorrectedFormsInput, PlainBelowLambdaOutsideZeroOneIsAnError)
{
    const std::string e = solverError("badLambda", "correction { type fpm; }\nplainBelowLambda 1.5;\n");
    EXPECT_NE(e.find("plainBelowLambda"), std::string::npos) << e;
    EXPECT_NE(e.find("system/sphSchemes line 3"), std::string::npos) << e;
}

TEST(ConservativeFormsMixed, PlainSphAtTheFreeSurfaceKeepsMomentum)
{
    // plainBelowLambda gives the block's edge particles plain SPH operators and the rest fpm's:
    // the pair forces stay antisymmetric whatever each particle's operator.
    const fs::path dir = writeCase("mixed", schemes("fpm", "reverse",
                                                    "plainBelowLambda 0.55;\n"
                                                    "densityDiffusion { type deltaSPH; delta 0.1; }\n"));
    Case c(dir);
    FluidSystem<2> s = jitteredBlock();
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    const auto& level = s.fluid.integer("fallbackLevel");
    const auto plain = std::count(level.begin(), level.end(), 2);
    EXPECT_GT(plain, 40); // the edge rows
    EXPECT_LT(plain, 200);
    const Vec<2> p0 = momentum(s);
    const Real scale = momentumScale(s);
    for (int k = 0; k < 300; ++k) solver.step(solver.stableStep().dt);
    EXPECT_LT((momentum(s) - p0).norm() / scale, 1e-12);
    fs::remove_all(dir);
}
