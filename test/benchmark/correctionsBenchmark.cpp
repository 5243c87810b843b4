// Work-precision of the approximation layer (methods.md §2): for every correction the time of the
// weight computation, Correction::compute on prebuilt PairData, and the gradient error it gives,
// at several resolutions, so that cost and accuracy can be plotted together
// (etc/scripts/plotWorkPrecision.py).
//
// Particles: a square lattice of n x n on the unit square (dx = 1/n, V = dx^2), every coordinate
// moved by up to 20% of dx (fixed seed), n = 32, 64, 128, 256. Cubic spline, h = 1.3 dx (about 21
// neighbours, self included), gather form. No ghost particles: the support is truncated at the
// boundary, which is where the uncorrected methods fail.
// Field: f = sin(2 pi x) cos(2 pi y). The cut methods dfpm and kgfDsph get a straight
// discontinuity, the line 2x + y = 1.5 through (0.5, 0.5), and the field with a jump of 1 across
// it (f + 1 in front of the line; the exact gradient is the same), which is what they are for.
//
// Timed: compute() only (the neighbour list and the pair data are built once, untimed), with
// the thread count of OMP_NUM_THREADS. One benchmark "pairData" per resolution times
// buildPairData for scale. Counters (per benchmark, in the CSV):
//   nsPerParticle     wall time of one compute() per particle, in ns
//   maxErrG, rmsErrG  max and RMS over all particles of |<grad f>_i - grad f(x_i)|
//   maxErrGInterior, rmsErrGInterior  the same over particles at least 3h from the boundary
//   particles, pairsPerParticle, fallbacks, threads, resolution (n)
// (The console shows nsPerParticle with an "s" suffix, an inverted rate; the CSV has the number.)
#include "sph/core/Dictionary.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/corrections/PairData.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using sph::Real;
using Vec2 = sph::Vec<2>;

constexpr Real pi = 3.14159265358979323846;
constexpr Real hOverDx = 1.3;
constexpr Real jitter = 0.2;
constexpr unsigned seed = 12345u;
const int resolutions[] = {32, 64, 128, 256};

// The straight discontinuity of the cut methods: n . (x - p) = 0.
const Vec2 cutPoint(0.5, 0.5);
const Vec2 cutNormal(2.0, 1.0);
bool inFront(const Vec2& x) { return cutNormal.dot(x - cutPoint) >= 0.0; }

struct Method {
    const char* name;
    const char* dict; // the correction's dictionary
    bool cut;         // gets the field with the jump
};
const Method methods[] = {
    {"none", "type none;", false},
    {"cspm", "type cspm;", false},
    {"kernelGradientCorrection", "type kernelGradientCorrection;", false},
    {"fpm", "type fpm;", false},
    {"kgf", "type kgf;", false},
    {"dfpm", "type dfpm; discontinuity { type plane; point (0.5 0.5); normal (2 1); }", true},
    {"kgfDsph", "type kgfDsph; discontinuity { type plane; point (0.5 0.5); normal (2 1); }",
     true},
};

Real field(const Vec2& x) { return std::sin(2.0 * pi * x[0]) * std::cos(2.0 * pi * x[1]); }
Vec2 fieldGradient(const Vec2& x)
{
    return {2.0 * pi * std::cos(2.0 * pi * x[0]) * std::cos(2.0 * pi * x[1]),
            -2.0 * pi * std::sin(2.0 * pi * x[0]) * std::sin(2.0 * pi * x[1])};
}

// One resolution: particles, neighbour list and pair data, built once and shared.
struct Setup {
    int n = 0;
    Real dx = 0, h = 0;
    std::vector<Vec2> x;
    std::vector<Real> V, hs;
    std::vector<char> interior; // at least 3h from every side of the unit square
    std::unique_ptr<sph::Kernel> kernel;
    sph::NeighbourList list;
    sph::PairData<2> pairs;
};

std::unique_ptr<sph::Kernel> makeKernel()
{
    const sph::Dictionary d = sph::Dictionary::parse(
        "type cubicSpline; hOverDx " + std::to_string(hOverDx) + ";", "correctionsBenchmark");
    return sph::Kernel::New(d, 2);
}

const Setup& setup(int n)
{
    static std::map<int, std::unique_ptr<Setup>> cache;
    auto& s = cache[n];
    if (s) return *s;
    s = std::make_unique<Setup>();
    s->n = n;
    s->dx = 1.0 / n;
    s->h = hOverDx * s->dx;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> u(-1.0, 1.0);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const Real px = (i + 0.5) * s->dx + jitter * s->dx * u(rng);
            const Real py = (j + 0.5) * s->dx + jitter * s->dx * u(rng);
            s->x.emplace_back(px, py);
        }
    }
    const std::size_t np = s->x.size();
    s->V.assign(np, s->dx * s->dx);
    s->hs.assign(np, s->h);
    for (const Vec2& p : s->x) {
        const Real wall = std::min({p[0], 1.0 - p[0], p[1], 1.0 - p[1]});
        s->interior.push_back(wall >= 3.0 * s->h ? 1 : 0);
    }
    s->kernel = makeKernel();
    s->list = sph::findNeighbours<2>(s->x, s->kernel->radius(s->h));
    sph::buildPairData<2>(*s->kernel, s->x, s->V, s->hs, s->list, sph::PairSmoothing::Gather,
                          true, s->pairs);
    return *s;
}

int threadCount()
{
#if defined(_OPENMP)
    return omp_get_max_threads();
#else
    return 1;
#endif
}

struct Errors {
    Real max = 0, rms = 0, maxInterior = 0, rmsInterior = 0;
};

// Gradient errors of the weights for the smooth field (with the jump for a cut method).
Errors gradientErrors(const Setup& s, const sph::Weights<2>& w, bool jump)
{
    const std::size_t np = s.x.size();
    std::vector<Real> f(np);
    for (std::size_t i = 0; i < np; ++i) {
        f[i] = field(s.x[i]) + (jump && inFront(s.x[i]) ? 1.0 : 0.0);
    }
    std::vector<Vec2> g(np, Vec2::Zero());
    sph::gradient<2>(s.list, w, f, g);
    Errors e;
    Real sum = 0, sumInterior = 0;
    std::size_t interior = 0;
    for (std::size_t i = 0; i < np; ++i) {
        const Real err = (g[i] - fieldGradient(s.x[i])).norm();
        if (!(err <= e.max)) e.max = err; // NaN-propagating
        sum += err * err;
        if (s.interior[i]) {
            if (!(err <= e.maxInterior)) e.maxInterior = err;
            sumInterior += err * err;
            ++interior;
        }
    }
    e.rms = std::sqrt(sum / Real(np));
    e.rmsInterior = interior ? std::sqrt(sumInterior / Real(interior)) : std::nan("");
    return e;
}

void commonCounters(benchmark::State& state, const Setup& s)
{
    const double np = double(s.x.size());
    // kIsIterationInvariantRate | kInvert: seconds per (iteration x value); value = np * 1e-9
    // turns that into ns per particle.
    state.counters["nsPerParticle"] = benchmark::Counter(
        np * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["particles"] = np;
    state.counters["pairsPerParticle"] = double(s.list.pairs()) / np;
    state.counters["threads"] = threadCount();
    state.counters["resolution"] = s.n;
}

void weights(benchmark::State& state, const Method& m, int n)
{
    const Setup& s = setup(n);
    const sph::Dictionary d = sph::Dictionary::parse(m.dict, "correctionsBenchmark");
    const std::unique_ptr<sph::Correction> corr = sph::Correction::New(d);
    // One untimed run: the errors, and the timed runs reuse the storage (no page faults).
    sph::Weights<2> w;
    corr->compute(s.pairs, w);
    const Errors e = gradientErrors(s, w, m.cut);
    for (auto _ : state) {
        corr->compute(s.pairs, w);
        benchmark::DoNotOptimize(w.b.data());
        benchmark::ClobberMemory();
    }
    commonCounters(state, s);
    state.counters["fallbacks"] = double(w.fallbacks);
    state.counters["maxErrG"] = e.max;
    state.counters["rmsErrG"] = e.rms;
    state.counters["maxErrGInterior"] = e.maxInterior;
    state.counters["rmsErrGInterior"] = e.rmsInterior;
}

// For scale: the pair data the weights are computed from (kernel values and gradients).
void pairData(benchmark::State& state, int n)
{
    const Setup& s = setup(n);
    sph::PairData<2> p;
    sph::buildPairData<2>(*s.kernel, s.x, s.V, s.hs, s.list, sph::PairSmoothing::Gather, true, p);
    for (auto _ : state) {
        sph::buildPairData<2>(*s.kernel, s.x, s.V, s.hs, s.list, sph::PairSmoothing::Gather,
                              true, p);
        benchmark::DoNotOptimize(p.gradW.data());
        benchmark::ClobberMemory();
    }
    commonCounters(state, s);
}

} // namespace

int main(int argc, char** argv)
{
    // Names "weights/<method>/<n>" and "pairData/all/<n>" (plotWorkPrecision.py reads them).
    // The weights come first: the CSV header takes its counter columns from the first run, and
    // a later run may only have fewer (pairData has no error counters).
    for (int n : resolutions) {
        for (const Method& m : methods) {
            const std::string name = std::string("weights/") + m.name + "/" + std::to_string(n);
            benchmark::RegisterBenchmark(name.c_str(), weights, m, n)
                ->UseRealTime()
                ->Unit(benchmark::kMicrosecond);
        }
    }
    for (int n : resolutions) {
        benchmark::RegisterBenchmark(("pairData/all/" + std::to_string(n)).c_str(), pairData, n)
            ->UseRealTime()
            ->Unit(benchmark::kMicrosecond);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
