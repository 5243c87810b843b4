// Unit tests of the SPH kernels (methods.md §1, methods-reference.md §2). Every kernel is built
// through the registry (Kernel::New on a parsed dictionary) for 1D, 2D and 3D and checked for:
// normalisation (radial Gauss-Legendre quadrature), dW/dr against finite differences, shape
// against the reference table, W >= 0 and non-increasing, compact support, batch evaluate() equal
// to W()/dWdr() bit for bit; then the selection errors (misspelt type or keyword).
#include "sph/kernels/Kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace {

using sph::Real;

constexpr Real pi = 3.14159265358979323846;

// Smoothing lengths far apart, so that a wrong power of h in W or dW/dr cannot go unnoticed.
const std::vector<Real> smoothingLengths = {0.013, 1.7};

// The shapes of methods-reference.md §2, written out independently of the library (the cubic in
// its other, Monaghan & Lattanzio, form): w(q) up to a constant, the support, the spline knots.
struct Reference {
    Real support;
    std::function<Real(Real q, int dim)> shape;
};

const std::map<std::string, Reference>& references()
{
    static const std::map<std::string, Reference> refs = {
        {"cubicSpline",
         {2.0,
          [](Real q, int) {
              return q < 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * std::pow(2.0 - q, 3);
          }}},
        {"quinticSpline",
         {3.0,
          [](Real q, int) {
              const Real a = std::pow(3 - q, 5), b = std::pow(2 - q, 5), c = std::pow(1 - q, 5);
              return q < 1.0 ? a - 6 * b + 15 * c : q < 2.0 ? a - 6 * b : a;
          }}},
        {"wendlandC2",
         {2.0,
          [](Real q, int dim) {
              return dim == 1 ? std::pow(1 - q / 2, 3) * (1.5 * q + 1)
                              : std::pow(1 - q / 2, 4) * (2 * q + 1);
          }}},
        {"wendlandC4",
         {2.0,
          [](Real q, int dim) {
              return dim == 1 ? std::pow(1 - q / 2, 5) * (2 * q * q + 2.5 * q + 1)
                              : std::pow(1 - q / 2, 6) * (35.0 / 12.0 * q * q + 3 * q + 1);
          }}},
        {"gaussian", {3.0, [](Real q, int) { return std::exp(-q * q); }}},
    };
    return refs;
}

std::vector<std::string> kernelNames()
{
    std::vector<std::string> names;
    for (const auto& kv : references()) names.push_back(kv.first);
    return names; // sorted, like the registry
}

std::unique_ptr<sph::Kernel> makeKernel(const std::string& text, int dim)
{
    const sph::Dictionary dict = sph::Dictionary::parse(text, "test");
    return sph::Kernel::New(dict, dim);
}

// Measure of a spherical shell of radius r per unit dr: 2 (two sides), 2 pi r, 4 pi r^2.
Real shellMeasure(Real r, int dim)
{
    return dim == 1 ? 2.0 : dim == 2 ? 2.0 * pi * r : 4.0 * pi * r * r;
}

// Composite 5-point Gauss-Legendre over [0, support h] with 400 panels per unit of q and panel
// edges on every integer q (the spline knots), so no panel straddles a kink: error ~1e-15.
Real integrateOverSpace(const sph::Kernel& k, Real h)
{
    static const Real x[5] = {-0.9061798459866740, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459866740};
    static const Real wt[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
    const int panelsPerUnitQ = 400;
    const int panels = int(std::lround(k.support())) * panelsPerUnitQ;
    const Real width = k.support() * h / panels;
    Real sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        const Real mid = (p + 0.5) * width;
        Real panel = 0.0;
        for (int i = 0; i < 5; ++i) {
            const Real r = mid + 0.5 * width * x[i];
            panel += wt[i] * k.W(r, h) * shellMeasure(r, k.dim());
        }
        sum += 0.5 * width * panel;
    }
    return sum;
}

// Points q in (0, support) away from the knots (every integer q: 0, 1, 2, 3 and the cut).
std::vector<Real> samplePoints(Real support, int n)
{
    std::vector<Real> q;
    for (int i = 0; i < n; ++i) {
        const Real x = support * (i + 0.5) / n;
        if (std::abs(x - std::round(x)) > 1e-4) q.push_back(x);
    }
    // Close to the knots on purpose: the derivative must be right up to each end of a piece.
    for (Real knot = 0.0; knot <= support; knot += 1.0) {
        if (knot > 0.0) q.push_back(knot - 2e-4);
        if (knot < support) q.push_back(knot + 2e-4);
    }
    return q;
}

class KernelProperties : public ::testing::TestWithParam<std::tuple<std::string, int>> {
protected:
    void SetUp() override
    {
        name = std::get<0>(GetParam());
        dim = std::get<1>(GetParam());
        kernel = makeKernel("type " + name + "; hOverDx 1.3;", dim);
        ASSERT_TRUE(kernel);
        ref = &references().at(name);
    }
    std::string name;
    int dim = 0;
    std::unique_ptr<sph::Kernel> kernel;
    const Reference* ref = nullptr;
};

TEST_P(KernelProperties, ReportsDimensionSupportAndHOverDx)
{
    EXPECT_EQ(kernel->dim(), dim);
    EXPECT_EQ(kernel->support(), ref->support);
    EXPECT_EQ(kernel->hOverDx(), 1.3);
    EXPECT_DOUBLE_EQ(kernel->radius(1.7), ref->support * 1.7);
}

TEST_P(KernelProperties, IntegratesToOne)
{
    for (const Real h : smoothingLengths) {
        EXPECT_NEAR(integrateOverSpace(*kernel, h), 1.0, 1e-6) << name << " " << dim << "D h=" << h;
    }
}

TEST_P(KernelProperties, ShapeMatchesReferenceTable)
{
    // W(r)/W(0) must be w(q)/w(0) of the table; the normalisation test fixes the constant.
    const Real h = 1.7;
    const Real w0 = ref->shape(0.0, dim);
    for (const Real q : samplePoints(ref->support, 601)) {
        const Real expected = ref->shape(q, dim) / w0;
        const Real actual = kernel->W(q * h, h) / kernel->W(0.0, h);
        EXPECT_NEAR(actual, expected, 1e-12 + 1e-10 * expected)
            << name << " " << dim << "D q=" << q;
    }
}

TEST_P(KernelProperties, DerivativeMatchesFiniteDifferences)
{
    for (const Real h : smoothingLengths) {
        const std::vector<Real> qs = samplePoints(ref->support, 2000);
        Real scale = 0.0;
        for (const Real q : qs) scale = std::max(scale, std::abs(kernel->dWdr(q * h, h)));
        ASSERT_GT(scale, 0.0);
        // Fourth-order central differences with the stencil (+-4e-5 in q) inside one piece.
        const Real e = 2e-5 * h;
        for (const Real q : qs) {
            const Real r = q * h;
            const Real fd = (8.0 * (kernel->W(r + e, h) - kernel->W(r - e, h))
                             - (kernel->W(r + 2 * e, h) - kernel->W(r - 2 * e, h)))
                          / (12.0 * e);
            const Real exact = kernel->dWdr(r, h);
            // Relative, with a floor far below the derivative's size where it goes to zero.
            EXPECT_NEAR(fd, exact, 1e-6 * std::abs(exact) + 1e-10 * scale)
                << name << " " << dim << "D h=" << h << " q=" << q;
        }
    }
}

TEST_P(KernelProperties, NonNegativeNonIncreasingAndMaximalAtOrigin)
{
    for (const Real h : smoothingLengths) {
        const Real w0 = kernel->W(0.0, h);
        EXPECT_GT(w0, 0.0);
        EXPECT_EQ(kernel->dWdr(0.0, h), 0.0) << "the kernel must be smooth at r = 0";
        Real previous = w0;
        for (int i = 1; i <= 3000; ++i) {
            const Real r = (ref->support + 0.5) * h * i / 3000;
            const Real w = kernel->W(r, h);
            EXPECT_GE(w, 0.0) << name << " " << dim << "D r/h=" << r / h;
            EXPECT_LT(w, w0) << name << " " << dim << "D r/h=" << r / h;
            EXPECT_LE(w, previous) << name << " " << dim << "D r/h=" << r / h;
            EXPECT_LE(kernel->dWdr(r, h), 0.0) << name << " " << dim << "D r/h=" << r / h;
            previous = w;
        }
    }
}

TEST_P(KernelProperties, VanishesAtAndBeyondSupport)
{
    for (const Real h : smoothingLengths) {
        const Real rs = kernel->radius(h);
        // Just inside the support the kernel is still there (the test below is not vacuous).
        EXPECT_GT(kernel->W(rs * (1 - 1e-3), h), 0.0);
        for (const Real r : {rs, rs * (1 + 1e-12), rs * 1.01, 2.0 * rs, 1e3 * rs}) {
            EXPECT_EQ(kernel->W(r, h), 0.0) << name << " " << dim << "D r=" << r;
            EXPECT_EQ(kernel->dWdr(r, h), 0.0) << name << " " << dim << "D r=" << r;
        }
        EXPECT_EQ(kernel->w(ref->support), 0.0);
        EXPECT_EQ(kernel->dwdq(ref->support), 0.0);
    }
    // r = radius(h) exactly, for many h: r * (1/h) may round below the support, yet the pair
    // lies on the neighbour search's cut and must weigh nothing, alone or in a batch.
    std::vector<Real> r, h;
    for (int i = 0; i < 1000; ++i) {
        h.push_back(0.001 * std::pow(1.0123, i));
        r.push_back(kernel->radius(h.back()));
    }
    std::vector<Real> W(r.size(), 1.0), dW(r.size(), 1.0);
    kernel->evaluate(r.size(), r.data(), h.data(), W.data(), dW.data());
    for (std::size_t k = 0; k < r.size(); ++k) {
        EXPECT_EQ(kernel->W(r[k], h[k]), 0.0) << name << " " << dim << "D h=" << h[k];
        EXPECT_EQ(kernel->dWdr(r[k], h[k]), 0.0) << name << " " << dim << "D h=" << h[k];
        EXPECT_EQ(W[k], 0.0) << name << " " << dim << "D h=" << h[k];
        EXPECT_EQ(dW[k], 0.0) << name << " " << dim << "D h=" << h[k];
    }
}

TEST_P(KernelProperties, BatchEvaluateEqualsScalarBitForBit)
{
    std::vector<Real> r, h;
    for (const Real hk : {0.013, 0.37, 1.7}) {
        for (int i = 0; i <= 500; ++i) {
            r.push_back((ref->support + 0.5) * hk * i / 500);
            h.push_back(hk);
        }
        r.push_back(kernel->radius(hk));
        h.push_back(hk);
    }
    const std::size_t n = r.size();
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
    std::vector<Real> W(n, nan), dW(n, nan), Wonly(n, nan), dWonly(n, nan);
    kernel->evaluate(n, r.data(), h.data(), W.data(), dW.data());
    kernel->evaluate(n, r.data(), h.data(), Wonly.data(), nullptr);
    kernel->evaluate(n, r.data(), h.data(), nullptr, dWonly.data());
    for (std::size_t k = 0; k < n; ++k) {
        // EXPECT_EQ on doubles is exact equality, as intended.
        EXPECT_EQ(W[k], kernel->W(r[k], h[k])) << "r=" << r[k] << " h=" << h[k];
        EXPECT_EQ(dW[k], kernel->dWdr(r[k], h[k])) << "r=" << r[k] << " h=" << h[k];
        EXPECT_EQ(Wonly[k], W[k]);
        EXPECT_EQ(dWonly[k], dW[k]);
    }
}

INSTANTIATE_TEST_SUITE_P(AllKernels, KernelProperties,
                         ::testing::Combine(::testing::ValuesIn(kernelNames()),
                                            ::testing::Values(1, 2, 3)),
                         [](const ::testing::TestParamInfo<KernelProperties::ParamType>& info) {
                             return std::get<0>(info.param) + "_"
                                  + std::to_string(std::get<1>(info.param)) + "D";
                         });

// ---- run-time selection -------------------------------------------------------------------

std::string errorMessage(const std::function<void()>& f)
{
    try {
        f();
    } catch (const sph::Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no sph::Error thrown";
    return {};
}

bool contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

TEST(KernelSelection, LibraryRegistersExactlyTheFiveKernels)
{
    std::vector<std::string> fromLibsph;
    for (const auto& m : sph::Kernel::registry().models()) {
        EXPECT_FALSE(m.summary.empty()) << m.key;
        if (m.origin == "libsph") fromLibsph.push_back(m.key);
    }
    EXPECT_EQ(fromLibsph, kernelNames());
    EXPECT_EQ(sph::Kernel::registry().family(), "kernels");
    EXPECT_EQ(sph::Kernel::registry().modelName(), "kernel");
    EXPECT_EQ(sph::RegistryBase::find("kernels"), &sph::Kernel::registry());
}

TEST(KernelSelection, EveryListedKernelBuildsInEveryDimension)
{
    const std::vector<std::string> keys = sph::Kernel::registry().keys();
    for (const std::string& name : kernelNames()) {
        EXPECT_NE(std::find(keys.begin(), keys.end(), name), keys.end()) << name;
    }
    for (const std::string& key : keys) {
        for (int dim = 1; dim <= 3; ++dim) {
            const auto k = makeKernel("type " + key + "; hOverDx 1.3;", dim);
            ASSERT_TRUE(k) << key;
            EXPECT_EQ(k->dim(), dim);
            EXPECT_GT(k->W(0.0, 1.0), 0.0) << key;
        }
    }
}

TEST(KernelSelection, UnknownTypeNamesNearestMatchAndFile)
{
    const std::string msg = errorMessage([] { makeKernel("type cubicSplne; hOverDx 1.3;", 2); });
    EXPECT_TRUE(contains(msg, "cubicSplne")) << msg;
    EXPECT_TRUE(contains(msg, "'cubicSpline'")) << msg; // quoted: the suggestion, not the list
    EXPECT_TRUE(contains(msg, "test")) << msg;
    for (const std::string& name : kernelNames()) EXPECT_TRUE(contains(msg, name)) << msg;
}

TEST(KernelSelection, UnknownKeywordNamesItAndSuggestsHOverDx)
{
    const std::string msg = errorMessage([] { makeKernel("type cubicSpline; hOverDxx 1.3;", 2); });
    EXPECT_TRUE(contains(msg, "hOverDxx")) << msg;
    EXPECT_TRUE(contains(msg, "'hOverDx'")) << msg;
    EXPECT_TRUE(contains(msg, "test")) << msg;
}

TEST(KernelSelection, HOverDxDefaultsTo1p3AndIsRead)
{
    EXPECT_EQ(makeKernel("type wendlandC2;", 2)->hOverDx(), 1.3);
    EXPECT_EQ(makeKernel("type gaussian; hOverDx 1.5;", 3)->hOverDx(), 1.5);
}

TEST(KernelSelection, RejectsNonPositiveHOverDx)
{
    for (const std::string value : {"0", "-1.3"}) {
        const std::string msg =
            errorMessage([&] { makeKernel("type cubicSpline; hOverDx " + value + ";", 2); });
        EXPECT_TRUE(contains(msg, "hOverDx")) << msg;
        EXPECT_TRUE(contains(msg, "positive")) << msg;
        EXPECT_TRUE(contains(msg, "test")) << msg;
    }
}

TEST(KernelSelection, RejectsDimensionOutsideOneToThree)
{
    for (const int dim : {0, 4, -1}) {
        const std::string msg = errorMessage([&] { makeKernel("type cubicSpline;", dim); });
        const std::string expected =
            "dimension must be 1, 2 or 3 (got " + std::to_string(dim) + ")";
        EXPECT_TRUE(contains(msg, expected)) << msg;
    }
}

} // namespace
