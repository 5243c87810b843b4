// Unit tests of the particle-approximation corrections (methods.md §2, methods-reference.md §1):
// linear reproduction of fpm, kgf and kernelGradientCorrection on jittered blocks in 1D/2D/3D
// (every particle, corners and edges included), the weaker properties of none and cspm, the
// fallback chains (isolated particle, collinear neighbours, regular interior), second-order
// convergence of the corrected gradients, the operators and pair data, and the selection errors.
// Pair data is built as a solver would: findNeighbours + buildPairData, kernels via Kernel::New.
#include "sph/core/Error.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using sph::Dictionary;
using sph::Real;
template <int D>
using Vec = sph::Vec<D>;

// SplitMix64: deterministic and identical on every platform (std distributions are not).
class Jitter {
public:
    explicit Jitter(std::uint64_t seed) : state_(seed) {}
    Real uniform() // in [-1, 1)
    {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return Real(z >> 11) * 0x1.0p-52 - 1.0;
    }

private:
    std::uint64_t state_;
};

// n^D particles at (index + 1/2 + jitter u) dx, u uniform in [-1, 1).
template <int D>
std::vector<Vec<D>> block(int n, Real dx, Real jitter, std::uint64_t seed = 1)
{
    Jitter random(seed);
    std::vector<Vec<D>> x;
    int total = 1;
    for (int d = 0; d < D; ++d) total *= n;
    for (int c = 0; c < total; ++c) {
        Vec<D> p;
        int rest = c;
        for (int d = 0; d < D; ++d) {
            p[d] = (rest % n + 0.5 + jitter * random.uniform()) * dx;
            rest /= n;
        }
        x.push_back(p);
    }
    return x;
}

std::unique_ptr<sph::Kernel> cubicSpline(int dim)
{
    return sph::Kernel::New(Dictionary::parse("type cubicSpline;", "test"), dim);
}

std::unique_ptr<sph::Correction> correction(const std::string& text)
{
    return sph::Correction::New(Dictionary::parse(text, "system/sphSchemes"));
}

// Particles with uniform volume dx^D and smoothing length hOverDx dx, their neighbour list and
// pair data. Not copyable: the pair data points at the list.
template <int D>
struct Particles {
    std::vector<Vec<D>> x;
    std::vector<Real> V, h;
    sph::NeighbourList list;
    sph::PairData<D> pairs;

    Particles(std::vector<Vec<D>> positions, Real dx, Real hOverDx, bool withGradient = true,
              sph::PairSmoothing smoothing = sph::PairSmoothing::Gather)
        : x(std::move(positions)), V(x.size(), std::pow(dx, D)), h(x.size(), hOverDx * dx)
    {
        const auto kernel = cubicSpline(D);
        list = sph::findNeighbours<D>(x, kernel->radius(hOverDx * dx));
        sph::buildPairData<D>(*kernel, x, V, h, list, smoothing, withGradient, pairs);
    }
    Particles(const Particles&) = delete;
    Particles& operator=(const Particles&) = delete;
};

template <int D>
sph::Weights<D> weightsOf(const std::string& model, const sph::PairData<D>& p)
{
    sph::Weights<D> w;
    correction("type " + model + ";")->compute(p, w);
    return w;
}

// The approximations of f at every particle.
template <int D, class F>
void approximate(const Particles<D>& s, const sph::Weights<D>& w, const F& f,
                 std::vector<Real>& value, std::vector<Vec<D>>& grad)
{
    std::vector<Real> fj(s.x.size());
    for (std::size_t j = 0; j < s.x.size(); ++j) fj[j] = f(s.x[j]);
    sph::interpolate(s.list, w, fj, value);
    sph::gradient(s.list, w, fj, grad);
}

// ---- linear reproduction ---------------------------------------------------------------------

template <int D>
Vec<D> slope()
{
    Vec<D> g;
    const Real c[3] = {2.0, -3.0, 0.5};
    for (int d = 0; d < D; ++d) g[d] = c[d];
    return g;
}

// Every particle of a jittered block (corners, edges, faces included), compact cubic spline,
// h = 1.3 dx: gradient (and value if `value`) of f = 1 + g.x exact to 1e-12 relative, level 0.
template <int D>
void expectLinearReproduction(const std::string& model, int n, bool value)
{
    const Real dx = 1.0 / n;
    const Particles<D> s(block<D>(n, dx, 0.2, 7 + D), dx, 1.3);
    const sph::Weights<D> w = weightsOf(model, s.pairs);
    const Vec<D> g = slope<D>();
    auto f = [&](const Vec<D>& x) { return 1.0 + g.dot(x); };
    std::vector<Real> fi;
    std::vector<Vec<D>> gi;
    approximate(s, w, f, fi, gi);

    Real fScale = 0.0;
    for (const auto& x : s.x) fScale = std::max(fScale, std::abs(f(x)));
    Real worstValue = 0.0, worstGradient = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        ASSERT_EQ(w.level[i], 0) << model << " " << D << "D particle " << i << " fell back";
        worstGradient = std::max(worstGradient, (gi[i] - g).norm() / g.norm());
        worstValue = std::max(worstValue, std::abs(fi[i] - f(s.x[i])) / fScale);
    }
    EXPECT_LT(worstGradient, 1e-12) << model << " " << D << "D gradient";
    if (value) EXPECT_LT(worstValue, 1e-12) << model << " " << D << "D value";
    EXPECT_EQ(w.fallbacks, 0u);
}

TEST(CorrectionLinear, FpmReproducesLinearFieldsEverywhere)
{
    expectLinearReproduction<1>("fpm", 21, true);
    expectLinearReproduction<2>("fpm", 12, true);
    expectLinearReproduction<3>("fpm", 7, true);
}

TEST(CorrectionLinear, KgfReproducesLinearFieldsEverywhere)
{
    expectLinearReproduction<1>("kgf", 21, true);
    expectLinearReproduction<2>("kgf", 12, true);
    expectLinearReproduction<3>("kgf", 7, true);
}

TEST(CorrectionLinear, KernelGradientCorrectionReproducesLinearGradientsEverywhere)
{
    expectLinearReproduction<1>("kernelGradientCorrection", 21, false);
    expectLinearReproduction<2>("kernelGradientCorrection", 12, false);
    expectLinearReproduction<3>("kernelGradientCorrection", 7, false);
}

// For a radial kernel grad_i W_ij is parallel to d_ij, so M = sum V grad W (x) d is symmetric and
// a transposed M would go unnoticed above. Bonet-Lok and FPM stay exact for any test-function
// vectors, so rotating every grad W (as an anisotropic kernel would) exposes M^T, and any other
// mix-up of the test functions (rows) with the basis (columns).
template <int D>
void expectExactWithRotatedKernelGradients(const std::string& model,
                                           const Eigen::Matrix<Real, D, D>& rotation)
{
    const Real dx = 0.1;
    Particles<D> s(block<D>(D == 2 ? 10 : 6, dx, 0.2, 23), dx, 1.3);
    for (auto& g : s.pairs.gradW) g = rotation * g;
    const sph::Weights<D> w = weightsOf(model, s.pairs);
    const Vec<D> g = slope<D>();
    std::vector<Real> fi;
    std::vector<Vec<D>> gi;
    approximate(s, w, [&](const Vec<D>& x) { return 1.0 + g.dot(x); }, fi, gi);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        ASSERT_EQ(w.level[i], 0) << model << " " << D << "D particle " << i;
        EXPECT_LT((gi[i] - g).norm(), 1e-12 * g.norm()) << model << " " << D << "D particle " << i;
    }
}

TEST(CorrectionLinear, KernelGradientCorrectionUsesMNotItsTranspose)
{
    const Eigen::Matrix2d r2 = Eigen::Rotation2Dd(0.4).toRotationMatrix();
    const Eigen::Matrix3d r3 = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())
                                   .toRotationMatrix();
    for (const char* model : {"kernelGradientCorrection", "fpm"}) {
        expectExactWithRotatedKernelGradients<2>(model, r2);
        expectExactWithRotatedKernelGradients<3>(model, r3);
    }
}

TEST(CorrectionLinear, KgfNeedsNoKernelGradient)
{
    const Real dx = 0.1;
    const Particles<2> s(block<2>(10, dx, 0.2, 3), dx, 1.3, /*withGradient*/ false);
    EXPECT_TRUE(s.pairs.gradW.empty());
    const auto kgf = correction("type kgf;");
    EXPECT_FALSE(kgf->needsKernelGradient());
    sph::Weights<2> w;
    kgf->compute(s.pairs, w);
    const Vec<2> g = slope<2>();
    std::vector<Real> fi;
    std::vector<Vec<2>> gi;
    approximate(s, w, [&](const Vec<2>& x) { return 1.0 + g.dot(x); }, fi, gi);
    for (std::size_t i = 0; i < s.x.size(); ++i) EXPECT_LT((gi[i] - g).norm(), 1e-12 * g.norm());
    // The others do need it, and say so instead of reading an empty array.
    EXPECT_THROW(weightsOf<2>("fpm", s.pairs), sph::Error);
}

// Constant fields: CSPM and the Shepard values of KGC are C0 everywhere, plain SPH is not at a
// truncated support; CSPM gradients of a linear field are exact in 1D only.
TEST(CorrectionLinear, CspmAndNoneHaveTheDocumentedWeakerProperties)
{
    const Real dx = 0.1;
    const Particles<2> s(block<2>(10, dx, 0.2, 5), dx, 1.3);
    const Vec<2> g = slope<2>();
    auto constant = [](const Vec<2>&) { return 3.0; };
    auto linear = [&](const Vec<2>& x) { return 1.0 + g.dot(x); };
    std::vector<Real> fi;
    std::vector<Vec<2>> gi;
    for (const char* model : {"cspm", "kernelGradientCorrection"}) {
        approximate(s, weightsOf<2>(model, s.pairs), constant, fi, gi);
        for (Real v : fi) EXPECT_NEAR(v, 3.0, 1e-13) << model;
    }
    approximate(s, weightsOf<2>("cspm", s.pairs), linear, fi, gi);
    Real cspmWorst = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i)
        cspmWorst = std::max(cspmWorst, (gi[i] - g).norm());
    EXPECT_GT(cspmWorst, 1e-3) << "2D CSPM on jittered particles should not be exact";

    approximate(s, weightsOf<2>("none", s.pairs), constant, fi, gi);
    EXPECT_LT(fi[0], 3.0 * 0.7) << "SPH at a corner sees about a quarter of its support";
    EXPECT_FALSE(correction("type none;")->usesMatrices());

    const Particles<1> line(block<1>(21, dx, 0.2, 9), dx, 1.3);
    std::vector<Vec<1>> gi1;
    approximate(line, weightsOf<1>("cspm", line.pairs),
                [](const Vec<1>& x) { return 1.0 + 3.0 * x[0]; }, fi, gi1);
    for (const auto& d : gi1) EXPECT_NEAR(d[0], 3.0, 1e-12);
}

// Above the OpenMP threshold (1024 targets): exact still, and the same bits with one
// thread as with several (every target is computed on its own).
TEST(CorrectionLinear, LargeSetsAreExactAndIndependentOfTheThreadCount)
{
    const int n = 70;
    const Real dx = 1.0 / n;
    const Particles<2> s(block<2>(n, dx, 0.2, 29), dx, 1.3);
    ASSERT_GT(s.x.size(), 4096u);
    for (const char* model : {"fpm", "kgf", "dfpm"}) {
        const bool cut = std::string(model) == "dfpm";
        const auto c = correction(std::string("type ") + model + ";"
                                  + (cut ? " discontinuity { type plane; point (0.5 0.5);"
                                           " normal (1 1); }"
                                         : ""));
        sph::Weights<2> many, one;
        c->compute(s.pairs, many);
#if defined(_OPENMP)
        const int threads = omp_get_max_threads();
        omp_set_num_threads(1);
        c->compute(s.pairs, one);
        omp_set_num_threads(threads);
        EXPECT_EQ(many.a, one.a) << model;
        EXPECT_EQ(many.b, one.b) << model;
        EXPECT_EQ(many.level, one.level) << model;
#endif
        EXPECT_EQ(many.fallbacks, 0u) << model;
        const Vec<2> g = slope<2>();
        std::vector<Real> fi;
        std::vector<Vec<2>> gi;
        auto f = [&](const Vec<2>& x) {
            return cut && x[0] + x[1] >= 1.0 ? 5.0 - g.dot(x) : g.dot(x);
        };
        approximate(s, many, f, fi, gi);
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            ASSERT_NEAR(fi[i], f(s.x[i]), 1e-12 * 5.0) << model << " particle " << i;
        }
    }
}

// ---- fallbacks -------------------------------------------------------------------------------

template <int D>
bool finite(const sph::Weights<D>& w)
{
    for (Real a : w.a)
        if (!std::isfinite(a)) return false;
    for (const auto& b : w.b)
        if (!b.allFinite()) return false;
    return true;
}

// A regular lattice plus one particle far from all others: only itself in its support.
TEST(CorrectionFallback, IsolatedParticleFallsBackToTheEndOfTheChain)
{
    const Real dx = 0.1;
    auto x = block<2>(8, dx, 0.0);
    x.push_back(Vec<2>(5.0, 5.0));
    const Particles<2> s(x, dx, 1.3);
    const std::size_t lone = x.size() - 1;
    ASSERT_EQ(s.list.count(lone), 1u);
    const std::size_t interior = 3 * 8 + 3;
    const struct {
        const char* model;
        int chain;
    } cases[] = {{"fpm", 2}, {"kgf", 2}, {"kernelGradientCorrection", 2}, {"cspm", 1},
                 {"none", 0}, {"dfpm", 2}};
    for (const auto& c : cases) {
        std::string text = std::string("type ") + c.model + ";";
        if (text == "type dfpm;")
            text += " discontinuity { type plane; point (0.4 0); normal (1 0); }";
        sph::Weights<2> w;
        correction(text)->compute(s.pairs, w);
        EXPECT_EQ(w.level[lone], c.chain) << c.model;
        EXPECT_EQ(w.level[interior], 0) << c.model;
        EXPECT_EQ(w.fallbacks, std::size_t(std::count_if(w.level.begin(), w.level.end(),
                                                         [](int l) { return l > 0; })));
        EXPECT_GE(w.fallbacks, c.chain > 0 ? 1u : 0u) << c.model;
        // Plain SPH at the end of the chain: a = W(0) V, no gradient.
        const std::size_t k = std::size_t(s.pairs.self[lone]);
        EXPECT_DOUBLE_EQ(w.a[k], s.pairs.W[k] * s.pairs.V[k]) << c.model;
        EXPECT_EQ(w.b[k], Vec<2>::Zero()) << c.model;
        EXPECT_TRUE(finite(w)) << c.model;
    }
}

// Collinear particles in 2D: every matrix is singular. Along a slanted line the diagonal CSPM
// normalisation still works (level 1); along the x axis its y moment vanishes too (level 2).
TEST(CorrectionFallback, CollinearNeighboursFallBackWithFiniteWeights)
{
    const Real dx = 0.1;
    for (const Vec<2> direction : {Vec<2>(1.0, 0.3), Vec<2>(1.0, 0.0)}) {
        std::vector<Vec<2>> x;
        for (int i = 0; i < 15; ++i) x.push_back(i * dx * direction.normalized());
        const Particles<2> s(x, dx, 1.3);
        const bool slanted = direction[1] != 0.0;
        for (const char* model : {"fpm", "kgf", "kernelGradientCorrection"}) {
            const sph::Weights<2> w = weightsOf<2>(model, s.pairs);
            EXPECT_EQ(w.fallbacks, x.size()) << model;
            for (int level : w.level) EXPECT_EQ(level, slanted ? 1 : 2) << model;
            EXPECT_TRUE(finite(w)) << model;
        }
    }
}

TEST(CorrectionFallback, RegularInteriorParticlesUseTheSelectedMethod)
{
    const Real dx = 0.05;
    const Particles<3> s(block<3>(9, dx, 0.0), dx, 1.3);
    for (const char* model : {"fpm", "kgf", "kernelGradientCorrection", "cspm"}) {
        const sph::Weights<3> w = weightsOf<3>(model, s.pairs);
        EXPECT_EQ(w.fallbacks, 0u) << model;
        EXPECT_EQ(w.level[4 * 81 + 4 * 9 + 4], 0) << model;
    }
}

// A tighter condition limit makes one-sided supports fall back: the limit is honoured.
TEST(CorrectionFallback, MaxConditionNumberIsHonoured)
{
    const Real dx = 0.1;
    const Particles<2> s(block<2>(10, dx, 0.2, 11), dx, 1.3);
    sph::Weights<2> loose, tight;
    correction("type fpm; maxConditionNumber 1e12;")->compute(s.pairs, loose);
    correction("type fpm; maxConditionNumber 1.5;")->compute(s.pairs, tight);
    EXPECT_EQ(loose.fallbacks, 0u);
    EXPECT_GT(tight.fallbacks, 0u);
    EXPECT_THROW(correction("type fpm; maxConditionNumber 0.5;"), sph::Error);
}

// ---- convergence -----------------------------------------------------------------------------

// Max gradient error of f = sin(x) cos(y) over the fixed interior square [0.3, 0.7]^2 of a
// regular lattice on [0, 1]^2 with spacing dx.
Real interiorGradientError(const std::string& model, int n)
{
    const Real dx = 1.0 / n;
    const Particles<2> s(block<2>(n, dx, 0.0), dx, 1.3);
    std::vector<Real> fi;
    std::vector<Vec<2>> gi;
    approximate(s, weightsOf<2>(model, s.pairs),
                [](const Vec<2>& x) { return std::sin(x[0]) * std::cos(x[1]); }, fi, gi);
    Real worst = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        const Vec<2>& x = s.x[i];
        if (x.minCoeff() < 0.3 || x.maxCoeff() > 0.7) continue;
        const Vec<2> exact(std::cos(x[0]) * std::cos(x[1]), -std::sin(x[0]) * std::sin(x[1]));
        worst = std::max(worst, (gi[i] - exact).norm());
    }
    return worst;
}

TEST(CorrectionConvergence, CorrectedGradientsAreSecondOrderInTheInterior)
{
    for (const char* model : {"fpm", "kgf", "kernelGradientCorrection"}) {
        const Real coarse = interiorGradientError(model, 20);
        const Real fine = interiorGradientError(model, 40);
        const Real order = std::log2(coarse / fine);
        EXPECT_GT(order, 1.8) << model << ": errors " << coarse << " " << fine;
        EXPECT_LT(order, 2.5) << model << ": errors " << coarse << " " << fine;
    }
    // Plain SPH at fixed h/dx is not consistent: its error does not go away.
    const Real coarse = interiorGradientError("none", 20), fine = interiorGradientError("none", 40);
    EXPECT_LT(std::log2(coarse / fine), 0.5) << "none: errors " << coarse << " " << fine;
}

// ---- pair data and operators -----------------------------------------------------------------

TEST(CorrectionPairData, GeometryKernelValuesAndOperators)
{
    const Real dx = 0.1;
    const Particles<2> s(block<2>(6, dx, 0.2, 13), dx, 1.3, true, sph::PairSmoothing::Average);
    const auto kernel = cubicSpline(2);
    const auto& p = s.pairs;
    ASSERT_EQ(p.pairs(), s.list.pairs());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        EXPECT_EQ(s.list.neighbours[std::size_t(p.self[i])], std::int32_t(i));
        for (auto k = s.list.offsets[i]; k < s.list.offsets[i + 1]; ++k) {
            const std::size_t j = std::size_t(s.list.neighbours[std::size_t(k)]);
            const Vec<2> d = s.x[j] - s.x[i];
            EXPECT_EQ(p.dx[std::size_t(k)], d);
            const Real r = d.norm(), h = 0.5 * (s.h[i] + s.h[j]);
            EXPECT_DOUBLE_EQ(p.W[std::size_t(k)], kernel->W(r, h));
            const Vec<2> grad = r > 0 ? Vec<2>(-kernel->dWdr(r, h) * d / r) : Vec<2>::Zero();
            EXPECT_LT((p.gradW[std::size_t(k)] - grad).norm(), 1e-12 * (1.0 + grad.norm()));
            // grad_i W points from i towards j (methods-reference §0).
            EXPECT_GE(p.gradW[std::size_t(k)].dot(d), 0.0);
        }
    }
    // divergence of v = (x, 2y) with FPM weights is 3 everywhere.
    sph::Weights<2> w = weightsOf<2>("fpm", p);
    std::vector<Vec<2>> v;
    for (const auto& x : s.x) v.push_back(Vec<2>(x[0], 2.0 * x[1]));
    std::vector<Real> div;
    sph::divergence(s.list, w, v, div);
    for (Real d : div) EXPECT_NEAR(d, 3.0, 1e-12);
    EXPECT_THROW(sph::divergence(s.list, w, std::vector<Vec<2>>(3), div), sph::Error);
}

TEST(CorrectionPairData, ListWithoutSelfIsAnError)
{
    const Real dx = 0.1;
    const auto x = block<2>(5, dx, 0.1, 17);
    const auto kernel = cubicSpline(2);
    sph::NeighbourList full = sph::findNeighbours<2>(x, kernel->radius(0.13));
    // The same lists with particle 7 left out of its own.
    sph::NeighbourList list;
    list.offsets.push_back(0);
    for (std::size_t i = 0; i < full.size(); ++i) {
        for (std::int32_t j : full[i])
            if (!(i == 7 && j == 7)) list.neighbours.push_back(j);
        list.offsets.push_back(sph::Index(list.neighbours.size()));
    }
    sph::PairData<2> p;
    const std::vector<Real> V(x.size(), dx * dx), h(x.size(), 0.13);
    EXPECT_NO_THROW(
        sph::buildPairData<2>(*kernel, x, V, h, full, sph::PairSmoothing::Gather, true, p));
    try {
        sph::buildPairData<2>(*kernel, x, V, h, list, sph::PairSmoothing::Gather, true, p);
        FAIL() << "expected sph::Error";
    } catch (const sph::Error& e) {
        EXPECT_NE(std::string(e.what()).find("particle 7 does not contain the particle itself"),
                  std::string::npos)
            << e.what();
    }
}

// ---- selection errors ------------------------------------------------------------------------

std::string errorOf(const std::string& text)
{
    try {
        correction(text);
    } catch (const sph::Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(CorrectionSelection, UnknownModelNamesFileLineAndNearestMatch)
{
    const std::string e = errorOf("// schemes\ntype fmp;\n");
    EXPECT_NE(e.find("Unknown correction 'fmp'"), std::string::npos) << e;
    EXPECT_NE(e.find("system/sphSchemes line 2"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'fpm'"), std::string::npos) << e;
}

TEST(CorrectionSelection, EveryModelIsRegistered)
{
    for (const char* model : {"none", "cspm", "kernelGradientCorrection", "fpm", "kgf", "dsph",
                              "dfpm", "kgfDsph", "discontinuityAware"}) {
        EXPECT_TRUE(sph::Correction::registry().contains(model)) << model;
    }
}

TEST(CorrectionSelection, UnknownKeysAreErrors)
{
    const std::string e = errorOf("type fpm;\nmaxConditionNumbr 1e6;\n");
    EXPECT_NE(e.find("Unknown keyword 'maxConditionNumbr'"), std::string::npos) << e;
    EXPECT_NE(e.find("line 2"), std::string::npos) << e;
    EXPECT_NE(e.find("maxConditionNumber"), std::string::npos) << e;
    // none reads no coefficients at all.
    EXPECT_NE(errorOf("type none; maxConditionNumber 1e6;").find("Unknown keyword"),
              std::string::npos);
    // Keys of the discontinuity sub-dictionary are checked too.
    const std::string d =
        errorOf("type dfpm;\ndiscontinuity { type plane; point (0.5); normal (1); nomral (1); }\n");
    EXPECT_NE(d.find("Unknown keyword 'nomral' in 'discontinuity'"), std::string::npos) << d;
    EXPECT_NE(errorOf("type dfpm; discontinuity { type plain; }").find("did you mean 'plane'"),
              std::string::npos);
    EXPECT_NE(errorOf("type dfpm;").find("discontinuity"), std::string::npos);
}

TEST(CorrectionSelection, DiscontinuityAwareWrapsRegisteredModels)
{
    EXPECT_EQ(correction("type discontinuityAware; correction kgf;"
                         " discontinuity { type region; }")
                  ->needsKernelGradient(),
              false);
    const std::string e = errorOf("type discontinuityAware;\ncorrection fmp;\n"
                                  "discontinuity { type region; }");
    EXPECT_NE(e.find("Unknown correction 'fmp'"), std::string::npos) << e;
    EXPECT_NE(e.find("line 2"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'fpm'"), std::string::npos) << e;
    EXPECT_NE(errorOf("type discontinuityAware; correction discontinuityAware;"
                      " discontinuity { type region; }")
                  .find("cannot wrap itself"),
              std::string::npos);
    EXPECT_NE(errorOf("type discontinuityAware; correction dfpm;"
                      " discontinuity { type region; }")
                  .find("already discontinuity-aware"),
              std::string::npos);
    // The inner model's keywords sit next to the wrapper's and are checked.
    EXPECT_NO_THROW(correction("type discontinuityAware; correction fpm; maxConditionNumber 1e4;"
                               " discontinuity { type region; }"));
}

TEST(CorrectionSelection, DiscontinuityOfTheWrongDimensionIsAClearError)
{
    const Real dx = 0.1;
    const Particles<2> s(block<2>(6, dx, 0.1, 19), dx, 1.3);
    const auto model = correction("type dfpm;\ndiscontinuity\n{\n    type plane;\n"
                                  "    point (0.5 0.5);\n    normal (1);\n}\n");
    sph::Weights<2> w;
    try {
        model->compute(s.pairs, w);
        FAIL() << "expected sph::Error";
    } catch (const sph::Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'normal' has 1 components but the particles are 2D"), std::string::npos)
            << m;
        EXPECT_NE(m.find("system/sphSchemes line 6"), std::string::npos) << m;
    }
    const auto region = correction("type dfpm; discontinuity { type region; }");
    EXPECT_THROW(region->compute(s.pairs, w), sph::Error); // PairData::region left empty
    EXPECT_NE(errorOf("type dfpm; discontinuity { type plane; point (0); normal (0); }")
                  .find("must not be zero"),
              std::string::npos);
}

} // namespace

// ---- compact gradient operators --------------------------------------------------------------

// GradientOperators give the gradient of the weights (same model, same fallback levels) for a
// non-linear field, on a jittered block with truncated supports and an isolated particle that
// falls back to the end of every chain; models without a compact form say so.
template <int D>
void expectOperatorsMatchWeights(const std::string& model)
{
    const int n = D == 3 ? 6 : D == 2 ? 14 : 30;
    const Real dx = 1.0 / n;
    auto x = block<D>(n, dx, 0.25, 3 + D);
    x.push_back(Vec<D>::Constant(5.0)); // isolated
    const Particles<D> s(x, dx, 1.3);
    const auto c = correction("type " + model + ";");
    sph::Weights<D> w;
    c->compute(s.pairs, w);
    sph::GradientOperators<D> ops;
    ASSERT_TRUE(c->computeOperators(s.pairs, ops)) << model;
    EXPECT_EQ(ops.level, w.level) << model << " " << D << "D";
    EXPECT_EQ(ops.fallbacks, w.fallbacks) << model << " " << D << "D";
    if (model != "none") EXPECT_GT(ops.fallbacks, 0u) << model; // the isolated particle

    std::vector<Real> f(s.x.size());
    for (std::size_t j = 0; j < s.x.size(); ++j) f[j] = std::sin(3.0 * s.x[j].sum()) + s.x[j].squaredNorm();
    // The weights in difference form, sum_k b_k (f_j - f_i): the same as sum_k b_k f_j for the
    // corrected models (exact for constants), the form solvers use for plain SPH.
    std::vector<Vec<D>> fromWeights(s.x.size(), Vec<D>::Zero()), fromOperators;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        for (auto k = s.list.offsets[i]; k < s.list.offsets[i + 1]; ++k) {
            fromWeights[i] += w.b[std::size_t(k)] * (f[std::size_t(s.list.neighbours[std::size_t(k)])] - f[i]);
        }
    }
    sph::gradient(s.pairs, ops, f, fromOperators);
    // The same operators from precomputed per-target sums (what the flow solver supplies).
    sph::PairData<D> withMoments = s.pairs;
    sph::accumulateMoments(withMoments);
    sph::GradientOperators<D> fromSums;
    ASSERT_TRUE(c->computeOperators(withMoments, fromSums));
    EXPECT_EQ(fromSums.level, ops.level) << model << " " << D << "D";
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        const Real size = ops.G[i].cwiseAbs().maxCoeff();
        ASSERT_LE((fromSums.G[i] - ops.G[i]).cwiseAbs().maxCoeff(), 1e-12 * std::max(size, 1.0))
            << model << " " << D << "D particle " << i;
    }
    Real scale = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        scale = std::max(scale, fromWeights[i].norm());
        worst = std::max(worst, (fromWeights[i] - fromOperators[i]).norm());
    }
    EXPECT_GT(scale, 1.0);
    EXPECT_LT(worst, 1e-12 * scale) << model << " " << D << "D";
}

TEST(CorrectionOperators, MatchTheWeightsOfEveryMatrixModel)
{
    for (const char* model : {"none", "cspm", "kernelGradientCorrection", "fpm", "kgf"}) {
        expectOperatorsMatchWeights<1>(model);
        expectOperatorsMatchWeights<2>(model);
        expectOperatorsMatchWeights<3>(model);
    }
}

TEST(CorrectionOperators, CutModelsHaveNoCompactForm)
{
    const Real dx = 0.1;
    const Particles<2> s(block<2>(8, dx, 0.1), dx, 1.3);
    sph::GradientOperators<2> ops;
    EXPECT_FALSE(correction("type dfpm; discontinuity { type plane; point (0.4 0.4); normal (1 0); }")
                     ->computeOperators(s.pairs, ops));
}
