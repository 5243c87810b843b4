// Unit tests of the discontinuity-aware corrections on the seed paper's 1D consistency cases
// (methods.md §3: 10 particles on [0, 1], uniform and geometric spacing, h = 1.0 and 1.2 dx,
// gather form, cubic spline, jump at x = 0.5), the boundary deficiency of plain SPH, uncut FPM and
// KGF next to the jump, the 1D self-check of methods-reference §1.10 (qualitatively: its jitter
// is not reproducible), piecewise-linear fields across a line in 2D (plane and region cuts), and
// a plugin-style model cut through the generic filtered pair data.
#include "sph/core/Error.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace {

using sph::Dictionary;
using sph::Real;
template <int D>
using Vec = sph::Vec<D>;

std::unique_ptr<sph::Correction> correction(const std::string& text)
{
    return sph::Correction::New(Dictionary::parse(text, "system/sphSchemes"));
}

// Particles with given volumes and smoothing lengths, their neighbour list (radius from the
// largest h; the gather-form kernel zeroes the rest) and pair data. Not copyable.
template <int D>
struct Particles {
    std::vector<Vec<D>> x;
    std::vector<Real> V, h;
    sph::NeighbourList list;
    sph::PairData<D> pairs;

    Particles(std::vector<Vec<D>> positions, std::vector<Real> volume, std::vector<Real> smoothing)
        : x(std::move(positions)), V(std::move(volume)), h(std::move(smoothing))
    {
        const auto kernel = sph::Kernel::New(Dictionary::parse("type cubicSpline;", "test"), D);
        list = sph::findNeighbours<D>(x, kernel->radius(*std::max_element(h.begin(), h.end())));
        sph::buildPairData<D>(*kernel, x, V, h, list, sph::PairSmoothing::Gather, true, pairs);
    }
    Particles(const Particles&) = delete;
    Particles& operator=(const Particles&) = delete;
};

struct Approximation {
    std::vector<Real> f;
    std::vector<Real> dfdx; // first gradient component
    std::vector<int> level;
};

template <int D>
Approximation approximate(const std::string& dictText, const Particles<D>& s,
                          const std::function<Real(const Vec<D>&)>& field)
{
    sph::Weights<D> w;
    correction(dictText)->compute(s.pairs, w);
    std::vector<Real> fj;
    for (const auto& x : s.x) fj.push_back(field(x));
    Approximation out;
    std::vector<Vec<D>> grad;
    sph::interpolate(s.list, w, fj, out.f);
    sph::gradient(s.list, w, fj, grad);
    for (const auto& g : grad) out.dfdx.push_back(g[0]);
    out.level = w.level;
    return out;
}

// ---- the seed paper's 1D set-ups -------------------------------------------------------------

struct PaperCase {
    bool uniform;
    Real hOverDx;
    std::string name() const
    {
        return std::string(uniform ? "uniform" : "geometric") + ", h = " + std::to_string(hOverDx)
             + " dx";
    }
};
const PaperCase paperCases[] = {{true, 1.0}, {true, 1.2}, {false, 1.0}, {false, 1.2}};

// 10 cells on [0, 1]: dx_i = 0.1 or 0.0628 * 1.1^(i-1); particles at the cell centres,
// V_i = dx_i, h_i = factor dx_i.
struct Paper1D : Particles<1> {
    static std::vector<Real> spacing(bool uniform)
    {
        std::vector<Real> dx;
        for (int i = 0; i < 10; ++i) dx.push_back(uniform ? 0.1 : 0.0628 * std::pow(1.1, i));
        return dx;
    }
    static std::vector<Vec<1>> centres(const std::vector<Real>& dx)
    {
        std::vector<Vec<1>> x;
        Real left = 0.0;
        for (Real d : dx) {
            x.push_back(Vec<1>(left + 0.5 * d));
            left += d;
        }
        return x;
    }
    static std::vector<Real> scaled(std::vector<Real> v, Real factor)
    {
        for (Real& e : v) e *= factor;
        return v;
    }
    explicit Paper1D(const PaperCase& c)
        : Particles<1>(centres(spacing(c.uniform)), spacing(c.uniform),
                       scaled(spacing(c.uniform), c.hOverDx))
    {
    }
};

const char* cutAtHalf = " discontinuity { type plane; point (0.5); normal (1); }";

Real piecewiseConstant(const Vec<1>& x) { return x[0] < 0.5 ? 1.0 : 2.0; }
Real piecewiseConstantSlope(const Vec<1>&) { return 0.0; }
Real piecewiseLinear(const Vec<1>& x) { return x[0] < 0.5 ? x[0] : 2.0 * x[0]; }
Real piecewiseLinearSlope(const Vec<1>& x) { return x[0] < 0.5 ? 1.0 : 2.0; }

// f and f' exact to 1e-12 relative (to max |f|, max |f'| = 2) at every particle, level 0.
void expectExact(const std::string& model, const PaperCase& c, Real (*f)(const Vec<1>&),
                 Real (*slope)(const Vec<1>&), bool checkValue = true)
{
    const Paper1D s(c);
    const Approximation a = approximate<1>("type " + model + ";" + cutAtHalf, s, f);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        const std::string where = model + ", " + c.name() + ", x = " + std::to_string(s.x[i][0]);
        EXPECT_EQ(a.level[i], 0) << where;
        if (checkValue) EXPECT_NEAR(a.f[i], f(s.x[i]), 2e-12) << where;
        EXPECT_NEAR(a.dfdx[i], slope(s.x[i]), 2e-12) << where;
    }
}

TEST(CorrectionDiscontinuityPaper1D, PiecewiseConstantIsExactForAllCutMethods)
{
    for (const auto& c : paperCases)
        for (const char* model : {"dsph", "dfpm", "kgfDsph"})
            expectExact(model, c, piecewiseConstant, piecewiseConstantSlope);
}

TEST(CorrectionDiscontinuityPaper1D, PiecewiseLinearIsExactForDfpmAndKgfDsph)
{
    for (const auto& c : paperCases)
        for (const char* model : {"dfpm", "kgfDsph"})
            expectExact(model, c, piecewiseLinear, piecewiseLinearSlope);
}

// DSPH = CSPM + cut: the 1D CSPM gradient is exact for linear fields, the Shepard value is not
// where the one-sided support is truncated (the domain ends and the jump).
TEST(CorrectionDiscontinuityPaper1D, DsphGradientIsExactButNotTheValueOfALinearField)
{
    for (const auto& c : paperCases) {
        expectExact("dsph", c, piecewiseLinear, piecewiseLinearSlope, /*checkValue*/ false);
        const Paper1D s(c);
        const Approximation a = approximate<1>(std::string("type dsph;") + cutAtHalf, s,
                                               piecewiseLinear);
        EXPECT_GT(std::abs(a.f.front() - piecewiseLinear(s.x.front())), 1e-3) << c.name();
        EXPECT_GT(std::abs(a.f.back() - piecewiseLinear(s.x.back())), 1e-3) << c.name();
    }
}

// The cut pairs weigh nothing: every neighbour across x = 0.5 has a = 0 and b = 0.
TEST(CorrectionDiscontinuityPaper1D, CutPairsHaveZeroWeights)
{
    const Paper1D s({false, 1.2});
    for (const char* model : {"dsph", "dfpm", "kgfDsph"}) {
        sph::Weights<1> w;
        correction(std::string("type ") + model + ";" + cutAtHalf)->compute(s.pairs, w);
        std::size_t cut = 0;
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            for (auto k = s.list.offsets[i]; k < s.list.offsets[i + 1]; ++k) {
                const auto j = std::size_t(s.list.neighbours[std::size_t(k)]);
                if ((s.x[i][0] < 0.5) == (s.x[j][0] < 0.5)) continue;
                ++cut;
                EXPECT_EQ(w.a[std::size_t(k)], 0.0) << model;
                EXPECT_EQ(w.b[std::size_t(k)][0], 0.0) << model;
            }
        }
        EXPECT_GT(cut, 0u);
    }
}

// Plain SPH at h = 1.0 dx, uniform: the cubic spline gives W(0) V = 2/3 and W(dx) V = 1/6 (the
// neighbour at 2 dx = 2h weighs nothing), so sum_j W V = 1 inside and 5/6 at the ends:
// f = 5/6 at x = 0.05 (error -1/6), 2 * 5/6 at x = 0.95 (error -1/3); at the jump
// 2/3 + 1/6 + 2/6 = 7/6 at x = 0.45 (+1/6) and 4/3 + 1/6 + 1/3 = 11/6 at x = 0.55 (-1/6).
TEST(CorrectionDiscontinuityPaper1D, NoneShowsTheBoundaryDeficiency)
{
    const Paper1D s({true, 1.0});
    const Approximation a = approximate<1>("type none;", s, piecewiseConstant);
    EXPECT_NEAR(a.f[0] - 1.0, -1.0 / 6.0, 1e-14);
    EXPECT_NEAR(a.f[9] - 2.0, -1.0 / 3.0, 1e-14);
    EXPECT_NEAR(a.f[4] - 1.0, 1.0 / 6.0, 1e-14);
    EXPECT_NEAR(a.f[5] - 2.0, -1.0 / 6.0, 1e-14);
    for (std::size_t i : {1, 2, 3, 6, 7, 8})
        EXPECT_NEAR(a.f[i], piecewiseConstant(s.x[i]), 1e-14) << "interior particle " << i;
    // O(1/h) gradients at the ends and the jump: sum_j f_j grad W V = f W'(dx) V.
    EXPECT_GT(std::abs(a.dfdx[0]), 1.0);
    EXPECT_GT(std::abs(a.dfdx[4]), 1.0);
    // Even the cut does not help plain SPH: it loses C0 at the new truncated supports.
    const Approximation cut = approximate<1>(
        std::string("type discontinuityAware; correction none;") + cutAtHalf, s, piecewiseConstant);
    EXPECT_NEAR(cut.f[4] - 1.0, -1.0 / 6.0, 1e-14);
}

// Uncut FPM / KGF: exact wherever no neighbour across the jump has a non-zero kernel value, wrong
// where one has (the particles whose support reaches across x = 0.5).
TEST(CorrectionDiscontinuityPaper1D, UncutFpmAndKgfAreExactExceptNextToTheJump)
{
    for (const auto& c : paperCases) {
        const Paper1D s(c);
        std::vector<bool> reachesAcross(s.x.size(), false);
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            for (auto k = s.list.offsets[i]; k < s.list.offsets[i + 1]; ++k) {
                const auto j = std::size_t(s.list.neighbours[std::size_t(k)]);
                if ((s.x[i][0] < 0.5) != (s.x[j][0] < 0.5) && s.pairs.W[std::size_t(k)] > 1e-12)
                    reachesAcross[i] = true;
            }
        }
        EXPECT_GE(std::count(reachesAcross.begin(), reachesAcross.end(), true), 2) << c.name();
        for (const char* model : {"fpm", "kgf"}) {
            const std::string m = std::string("type ") + model + ";";
            const Approximation a = approximate<1>(m, s, piecewiseLinear);
            for (std::size_t i = 0; i < s.x.size(); ++i) {
                const Real error = std::abs(a.f[i] - piecewiseLinear(s.x[i]))
                                 + std::abs(a.dfdx[i] - piecewiseLinearSlope(s.x[i]));
                const std::string where = std::string(model) + ", " + c.name() + ", x = "
                                        + std::to_string(s.x[i][0]);
                if (reachesAcross[i]) EXPECT_GT(error, 1e-3) << where;
                else EXPECT_LT(error, 4e-12) << where;
            }
        }
    }
}

// ---- methods-reference §1.10: 21 jittered particles on [0, 2], h = 1.3 dx ----------------------

struct SelfCheck1D : Particles<1> {
    static std::vector<Vec<1>> positions()
    {
        // +-20% jitter of dx = 0.1 from a fixed, platform-independent sequence.
        std::vector<Vec<1>> x;
        for (int i = 0; i <= 20; ++i) {
            const Real u = std::fmod(std::sin(12.9898 * (i + 1)) * 43758.5453, 1.0); // (-1, 1)
            x.push_back(Vec<1>(0.1 * i + 0.02 * u));
        }
        return x;
    }
    SelfCheck1D()
        : Particles<1>(positions(), std::vector<Real>(21, 0.1), std::vector<Real>(21, 0.13))
    {
    }
};

Real line(const Vec<1>& x) { return 3.0 * x[0] + 1.0; }
Real lineWithJump(const Vec<1>& x) { return 3.0 * x[0] + 1.0 + (x[0] > 1.05 ? 5.0 : 0.0); }

TEST(CorrectionDiscontinuitySelfCheck1D, WallAndInteriorParticles)
{
    const SelfCheck1D s;
    const std::size_t wall = 0, interior = 10;
    const Approximation sph = approximate<1>("type none;", s, line);
    const Approximation cspm = approximate<1>("type cspm;", s, line);
    for (std::size_t i : {wall, interior}) {
        EXPECT_NEAR(cspm.dfdx[i], 3.0, 1e-12) << i; // 1D CSPM gradient exact ...
        EXPECT_GT(std::abs(sph.dfdx[i] - 3.0), 0.05) << i; // ... SPH's is not
    }
    EXPECT_GT(std::abs(cspm.f[wall] - line(s.x[wall])), 0.03); // O(h) value error at the wall
    // Half the support missing: sum_j W V is about 0.8 here (0.65 with the reference's jitter,
    // whose wall particle sits further out). b = grad W V (no difference form) gives an O(1/h)
    // gradient, about f_i W(0) = 5.4; the reference's 1.31 is the difference form.
    EXPECT_LT(sph.f[wall], 0.95 * line(s.x[wall]));
    EXPECT_GT(sph.dfdx[wall], 4.0);
    for (const char* model : {"fpm", "kgf"}) {
        const Approximation a = approximate<1>(std::string("type ") + model + ";", s, line);
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            EXPECT_NEAR(a.f[i], line(s.x[i]), 1e-12) << model << " " << i;
            EXPECT_NEAR(a.dfdx[i], 3.0, 1e-12) << model << " " << i;
        }
    }
}

TEST(CorrectionDiscontinuitySelfCheck1D, JumpIsSmearedByCspmAndResolvedByTheCut)
{
    const SelfCheck1D s;
    const std::string cut = " discontinuity { type plane; point (1.05); normal (1); }";
    std::size_t left = 0, right = 0; // the particles next to the jump on either side
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (s.x[i][0] < 1.05) left = i;
        else if (right == 0) right = i;
    }
    const Approximation cspm = approximate<1>("type cspm;", s, lineWithJump);
    const Approximation dsph = approximate<1>("type dsph;" + cut, s, lineWithJump);
    for (std::size_t i : {left, right}) {
        const Real exact = lineWithJump(s.x[i]);
        EXPECT_GT(std::abs(cspm.f[i] - exact), 1.0) << i; // the jump of 5 smeared
        EXPECT_NEAR(dsph.dfdx[i], 3.0, 1e-12) << i;
        EXPECT_LT(std::abs(dsph.f[i] - exact), 0.25) << i; // one-sided Shepard: O(h) only
        for (const char* model : {"dfpm", "kgfDsph"}) {
            const Approximation a = approximate<1>(std::string("type ") + model + ";" + cut, s,
                                                   lineWithJump);
            EXPECT_NEAR(a.f[i], exact, 1e-12) << model << " " << i;
            EXPECT_NEAR(a.dfdx[i], 3.0, 1e-12) << model << " " << i;
        }
    }
}

// ---- 2D: piecewise-linear fields across a straight line ----------------------------------------

struct Block2D : Particles<2> {
    static std::vector<Vec<2>> positions(int n, Real dx)
    {
        std::vector<Vec<2>> x;
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b) {
                const Real u = std::fmod(std::sin(12.9898 * a + 78.233 * b + 1.0) * 43758.5, 1.0);
                const Real v = std::fmod(std::sin(39.3468 * a + 11.135 * b + 2.0) * 24634.6, 1.0);
                x.push_back(Vec<2>((a + 0.5 + 0.2 * u) * dx, (b + 0.5 + 0.2 * v) * dx));
            }
        return x;
    }
    Block2D(int n, Real dx)
        : Particles<2>(positions(n, dx), std::vector<Real>(std::size_t(n * n), dx * dx),
                       std::vector<Real>(std::size_t(n * n), 1.3 * dx))
    {
    }
};

// The line through (0.5, 0.45) with normal (1, 0.3); f = 1 + 2x - y on the negative side,
// -3 + 0.5x + 4y on the other (a jump and a kink).
const Vec<2> linePoint(0.5, 0.45);
const Vec<2> lineNormal(1.0, 0.3);
bool positiveSide(const Vec<2>& x) { return (x - linePoint).dot(lineNormal) >= 0.0; }
Vec<2> slope2D(const Vec<2>& x) { return positiveSide(x) ? Vec<2>(0.5, 4.0) : Vec<2>(2.0, -1.0); }
Real field2D(const Vec<2>& x) { return (positiveSide(x) ? -3.0 : 1.0) + slope2D(x).dot(x); }

TEST(CorrectionDiscontinuity2D, PiecewiseLinearAcrossALineIsExactForDfpmAndKgfDsph)
{
    const Real dx = 1.0 / 16;
    Block2D s(16, dx);
    for (const auto& x : s.x) s.pairs.region.push_back(positiveSide(x) ? 7 : 3);
    const std::string plane = " discontinuity { type plane; point (0.5 0.45); normal (1 0.3); }";
    const std::string region = " discontinuity { type region; }";
    for (const std::string& model : {"dfpm", "kgfDsph"}) {
        for (const std::string& cut : {plane, region}) {
            sph::Weights<2> w;
            correction("type " + model + ";" + cut)->compute(s.pairs, w);
            std::vector<Real> fj, fi;
            for (const auto& x : s.x) fj.push_back(field2D(x));
            std::vector<Vec<2>> gi;
            sph::interpolate(s.list, w, fj, fi);
            sph::gradient(s.list, w, fj, gi);
            for (std::size_t i = 0; i < s.x.size(); ++i) {
                const std::string where = model + cut + " particle " + std::to_string(i);
                ASSERT_EQ(w.level[i], 0) << where;
                EXPECT_NEAR(fi[i], field2D(s.x[i]), 4e-12 * 4.0) << where;
                EXPECT_LT((gi[i] - slope2D(s.x[i])).norm(), 1e-12 * 4.0) << where;
            }
        }
    }
    // Uncut FPM smears the jump next to the line.
    sph::Weights<2> w;
    correction("type fpm;")->compute(s.pairs, w);
    std::vector<Real> fj, fi;
    for (const auto& x : s.x) fj.push_back(field2D(x));
    sph::interpolate(s.list, w, fj, fi);
    Real worst = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) worst = std::max(worst, std::abs(fi[i] - fj[i]));
    EXPECT_GT(worst, 0.1);
}

// ---- a plugin-style model: only computeWeights(PairData, Weights), no pair subsets -------------

// Shepard values only; the wrapper must cut it through the filtered pair data.
class TestShepard : public sph::CorrectionOf<TestShepard> {
public:
    explicit TestShepard(const Dictionary& dict) : CorrectionOf(dict) {}
    bool needsKernelGradient() const override { return false; }
    template <int Dim>
    void computeWeights(const sph::PairData<Dim>& p, sph::Weights<Dim>& w) const
    {
        for (std::size_t i = 0; i < p.targets(); ++i) {
            Real sum = 0.0;
            for (auto k = p.list->offsets[i]; k < p.list->offsets[i + 1]; ++k)
                sum += p.W[std::size_t(k)] * p.V[std::size_t(k)];
            for (auto k = p.list->offsets[i]; k < p.list->offsets[i + 1]; ++k)
                w.a[std::size_t(k)] = p.W[std::size_t(k)] * p.V[std::size_t(k)] / sum;
        }
    }
};
const sph::Register<sph::Correction, TestShepard> regTestShepard{"testCutShepard",
                                                                 "Shepard values (unit test)"};

TEST(CorrectionDiscontinuityPlugin, ModelWithoutPairSubsetsIsCutThroughFilteredPairData)
{
    const Paper1D s({false, 1.2});
    const Approximation plain = approximate<1>("type testCutShepard;", s, piecewiseConstant);
    const Approximation cut = approximate<1>(
        std::string("type discontinuityAware; correction testCutShepard;") + cutAtHalf, s,
        piecewiseConstant);
    Real plainWorst = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        EXPECT_NEAR(cut.f[i], piecewiseConstant(s.x[i]), 1e-14) << i;
        plainWorst = std::max(plainWorst, std::abs(plain.f[i] - piecewiseConstant(s.x[i])));
    }
    EXPECT_GT(plainWorst, 0.1);
}

} // namespace
