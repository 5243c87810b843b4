// libsphOmpRegionTimes.so: where a multi-threaded run loses time, per OpenMP parallel region.
// Preloaded into a run (etc/scripts/ompRegionTimes.py does that and names the regions), it wraps
// libgomp's GOMP_parallel, times every thread's part of every region and prints, per region
// (outlined function), at exit:
//   body   the threads' time in the region's work, summed over the threads;
//   wait   the time threads spend waiting for the others of the team: sum over the threads of
//          (own start - first start) + (last end - own end), i.e. late wake-ups and imbalance;
//   late   the first part of wait alone: the threads' late starts (wake-up latency);
//   share  the master's part of the work (0.5 on 2 balanced threads): above or below is an
//          uneven split of the work or of the CPUs' speeds;
//   fork   the master's time from the call to the first thread's start plus from the last
//          thread's end to the return (waking and joining the team);
//   gap    the master's time from the region's return to the next region's call: serial code.
// SPH_REGION_SKIP (seconds, default 0) leaves out the first seconds after the first region (the
// first steps allocate and fault in every array). Regions are keyed by their outlined function.
// GCC starts every parallel region of libsph through GOMP_parallel (`nm -D libsph.so | grep
// GOMP_` lists no other entry point); nested regions are not supported (libsph has none).
#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using Body = void (*)(void*);
using Parallel = void (*)(Body, void*, unsigned, unsigned);
constexpr int maxThreads = 64;
constexpr int maxRegions = 1024;

double now()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Call {
    Body body;
    void* data;
    double start[maxThreads];
    double end[maxThreads];
};

struct Totals {
    void* body = nullptr;
    long calls = 0;
    double work = 0, wait = 0, late = 0, masterWork = 0, fork = 0, gap = 0;
};

Totals totals[maxRegions];
int regions = 0;
int previous = -1; // the region whose gap is running
double previousEnd = 0, firstCall = 0, skip = -1;

void timedBody(void* p)
{
    auto* c = static_cast<Call*>(p);
    const int t = omp_get_thread_num();
    c->start[t] = now();
    c->body(c->data);
    c->end[t] = now();
}

int regionOf(Body body)
{
    for (int i = 0; i < regions; ++i)
        if (totals[i].body == reinterpret_cast<void*>(body)) return i;
    if (regions == maxRegions) return -1;
    totals[regions].body = reinterpret_cast<void*>(body);
    return regions++;
}

} // namespace

extern "C" void GOMP_parallel(Body body, void* data, unsigned threads, unsigned flags)
{
    static const auto real = reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
    if (skip < 0) {
        const char* s = std::getenv("SPH_REGION_SKIP");
        skip = s ? std::atof(s) : 0.0;
    }
    Call c{};
    c.body = body;
    c.data = data;
    const double t0 = now();
    if (firstCall == 0) firstCall = t0;
    const bool counted = t0 - firstCall >= skip;
    if (counted && previous >= 0) totals[previous].gap += t0 - previousEnd;
    real(timedBody, &c, threads, flags);
    const double t1 = now();
    const int k = counted ? regionOf(body) : -1;
    previous = k;
    previousEnd = t1;
    if (k < 0) return;
    double first = 1e300, last = 0, work = 0, wait = 0, late = 0;
    for (int t = 0; t < maxThreads; ++t) {
        if (c.end[t] == 0) continue;
        first = std::min(first, c.start[t]);
        last = std::max(last, c.end[t]);
        work += c.end[t] - c.start[t];
    }
    for (int t = 0; t < maxThreads; ++t) {
        if (c.end[t] == 0) continue;
        late += c.start[t] - first;
        wait += (c.start[t] - first) + (last - c.end[t]);
    }
    Totals& r = totals[k];
    ++r.calls;
    r.work += work;
    r.wait += wait;
    r.late += late;
    r.masterWork += c.end[0] - c.start[0];
    r.fork += (first - t0) + (t1 - last);
}

namespace {

// One line per region: the library file and the function's offset in it (the script names it).
__attribute__((destructor)) void report()
{
    double work = 0, wait = 0, late = 0, masterWork = 0, fork = 0, gap = 0;
    std::fprintf(stderr, "sphOmpRegionTimes: region calls body_ms wait_ms fork_ms gap_ms late_ms share\n");
    for (int i = 0; i < regions; ++i) {
        const Totals& r = totals[i];
        Dl_info info{};
        char name[512] = "?";
        if (dladdr(r.body, &info) && info.dli_fname) {
            std::snprintf(name, sizeof name, "%s+0x%lx", info.dli_fname,
                          static_cast<unsigned long>(static_cast<char*>(r.body) - static_cast<char*>(info.dli_fbase)));
        }
        std::fprintf(stderr, "sphOmpRegionTimes: %s %ld %.3f %.3f %.3f %.3f %.3f %.3f\n", name, r.calls, 1e3 * r.work,
                     1e3 * r.wait, 1e3 * r.fork, 1e3 * r.gap, 1e3 * r.late, r.masterWork / std::max(r.work, 1e-300));
        work += r.work;
        wait += r.wait;
        late += r.late;
        masterWork += r.masterWork;
        fork += r.fork;
        gap += r.gap;
    }
    std::fprintf(stderr, "sphOmpRegionTimes: TOTAL %d %.3f %.3f %.3f %.3f %.3f %.3f\n", regions, 1e3 * work, 1e3 * wait,
                 1e3 * fork, 1e3 * gap, 1e3 * late, masterWork / std::max(work, 1e-300));
}

} // namespace
