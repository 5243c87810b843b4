// sphThreadCapacity: how much faster this machine runs N threads than one, right now, on work
// that has nothing to share: every thread evaluates the cubic spline W(r) and dW/dr of its own
// 16384 distances into its own arrays (the solver's kernel pass: vectorised, throughput-bound,
// 384 KB a thread, in its core's L2), with no synchronisation inside the timing.
// On a bare 2-core machine this prints 2.0. On a virtual machine whose two CPUs the host places
// on the two hyperthreads of one physical core, or shares with other guests, it prints 1.3-1.6
// for minutes at a time: no solver's pair loops can scale better than that, so
// etc/scripts/benchmarkDamBreak.py runs this next to every thread-scaling sample and reports
// the two together. (A latency-bound probe, one long dependency chain, would still print 2.0 on
// two hyperthreads: they share the core's execution units, which such a chain leaves idle.)
//   sphThreadCapacity [--threads N (default: OMP max)] [--seconds S per measurement (0.3)]
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

// One unit of work: W and dW/dr of the cubic spline (h = 1) over the distances, as the solver's
// kernel pass does them. The caller reads the outputs, so the compiler keeps the work.
void sweep(const std::vector<double>& r, std::vector<double>& W, std::vector<double>& dW)
{
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i) {
        const double q = r[i], a = 2.0 - q, b = 1.0 - q;
        const double inner = q < 1.0, outer = q < 2.0;
        W[i] = outer * 0.25 * a * a * a - inner * b * b * b;
        dW[i] = -outer * 0.75 * a * a + inner * 3.0 * b * b;
    }
}

// Seconds for `units` sweeps on each of `threads` threads (the team started and lined up first,
// so its start-up is not timed); the slowest thread decides.
double timed(int threads, long units, double& sink)
{
    double seconds = 0.0, total = 0.0;
#pragma omp parallel num_threads(threads) reduction(+ : total)
    {
        const std::size_t n = 16384;
        std::vector<double> r(n), W(n), dW(n);
        for (std::size_t i = 0; i < n; ++i) r[i] = 2.2 * double(i) / double(n);
#pragma omp barrier
        const double t0 = omp_get_wtime();
        for (long u = 0; u < units; ++u) {
            sweep(r, W, dW);
            r[std::size_t(u) % n] += 1e-12 * W[std::size_t(u * 7) % n]; // each sweep needs the last
        }
        const double t = omp_get_wtime() - t0;
#pragma omp critical
        seconds = std::max(seconds, t);
        total += W[n / 3] + dW[n / 5];
    }
    sink += total;
    return seconds;
}

} // namespace

int main(int argc, char** argv)
{
    int threads = omp_get_max_threads();
    double target = 0.3;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
        else if (arg == "--seconds" && a + 1 < argc) target = std::atof(argv[++a]);
        else {
            std::fprintf(stderr, "Unknown argument '%s'; valid: --threads N, --seconds S\n", argv[a]);
            return 1;
        }
    }
    if (threads < 1 || !(target > 0.0)) {
        std::fprintf(stderr, "--threads must be >= 1 and --seconds > 0\n");
        return 1;
    }
    double sink = 0.0;
    // Calibrate the units to about `target` seconds on one thread.
    long units = 16;
    double one = timed(1, units, sink);
    while (one < 0.05) {
        units *= 4;
        one = timed(1, units, sink);
    }
    units = std::max(1L, long(double(units) * target / one));
    one = timed(1, units, sink);
    const double many = timed(threads, units, sink);
    std::printf("capacity %.3f  (%d threads; one thread %.3f s, %d threads %.3f s, each the same work)%s\n",
                double(threads) * one / many, threads, one, threads, many, sink < 0 ? " " : "");
    return 0;
}
