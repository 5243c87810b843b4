#pragma once
// body(first, count) on one contiguous block of [0, n) per OpenMP thread, for work that is a call
// on a range rather than a loop body: a batched virtual call (one per thread, never per item), a
// copy of every field of a particle set. On one thread below `threshold` items, where waking the
// thread team costs more than the work.
#include "sph/core/Types.hpp"

#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

// The library's one threshold for OpenMP loops over particles (or pairs): below it the loop runs
// on one thread, because waking the thread team (about 3 us a region on the 2-core test machine)
// costs more than the work; above, a per-target loop over ~25 pairs is already 100 times that.
// At 4096 the dam break's 2736 wall targets were searched serially at every Verlet rebuild and
// the droplet's 1600-particle colour gradient ran on one thread (14% of its time).
inline constexpr Index parallelThreshold = 1024;

template <class Body>
void inThreadBlocks(std::size_t n, Index threshold, const Body& body)
{
#pragma omp parallel if (Index(n) >= threshold)
    {
        std::size_t first = 0, count = n;
#ifdef _OPENMP
        const std::size_t threads = std::size_t(omp_get_num_threads());
        const std::size_t t = std::size_t(omp_get_thread_num());
        first = n * t / threads;
        count = n * (t + 1) / threads - first;
#endif
        body(first, count);
    }
}

} // namespace sph
