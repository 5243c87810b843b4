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
