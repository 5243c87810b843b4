// Neighbour search throughput: grid build + CSR search (both passes) on a jittered 2D lattice
// with radius 2 * 1.3 dx (support 2h, h = 1.3 dx: about 21 neighbours each, self included), for
// 1e4, 1e5 and 1e6 particles with 1 and 2 OpenMP threads. The grid and the list are reused
// between iterations, as in a time loop. Counter "pairs" is pairs found per second (wall time).
#include "sph/particles/NeighbourList.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using sph::Real;

// n particles row by row on a square lattice of spacing dx, each moved by up to 0.1 dx.
std::vector<sph::Vec<2>> jitteredLattice(std::int64_t n, Real dx, unsigned seed)
{
    const auto side = std::int64_t(std::ceil(std::sqrt(double(n))));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> jitter(-0.1 * dx, 0.1 * dx);
    std::vector<sph::Vec<2>> x;
    x.reserve(std::size_t(n));
    for (std::int64_t i = 0; i < n; ++i)
        x.emplace_back((Real(i % side) + 0.5) * dx + jitter(rng),
                       (Real(i / side) + 0.5) * dx + jitter(rng));
    return x;
}

void findNeighbours2D(benchmark::State& state)
{
    const std::int64_t n = state.range(0);
    const int threads = int(state.range(1));
#if defined(_OPENMP)
    const int previousThreads = omp_get_max_threads();
    omp_set_num_threads(threads);
#else
    if (threads > 1) {
        state.SkipWithError("built without OpenMP");
        return;
    }
#endif
    const Real dx = 1.0e-3;
    const Real radius = 2.0 * 1.3 * dx;
    const auto x = jitteredLattice(n, dx, 12345u);

    // One untimed search first: the timed ones then reuse the storage (no page faults), and a
    // single iteration of the 1e6 case is still representative.
    sph::CellGrid<2> grid(x, radius);
    sph::NeighbourList list;
    sph::findNeighbours(grid, x, x, radius, list);
    for (auto _ : state) {
        grid.build(x, radius);
        sph::findNeighbours(grid, x, x, radius, list);
        benchmark::DoNotOptimize(list.neighbours.data());
        benchmark::ClobberMemory();
    }
    const double pairs = double(list.pairs());
    state.counters["pairs"] = benchmark::Counter(pairs * double(state.iterations()),
                                                 benchmark::Counter::kIsRate);
    state.counters["perParticle"] = pairs / double(n);
#if defined(_OPENMP)
    omp_set_num_threads(previousThreads);
#endif
}

BENCHMARK(findNeighbours2D)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
