#include "sph/core/ThreadBalance.hpp"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

std::vector<double> ThreadBalance::rebalanced(const std::vector<double>& share, const std::vector<double>& seconds,
                                              double gain, double minShare)
{
    const std::size_t threads = share.size();
    // A thread's time below a microsecond is clock resolution, not a rate.
    constexpr double floorSeconds = 1e-6;
    std::vector<double> rate(threads);
    double total = 0.0;
    for (std::size_t t = 0; t < threads; ++t) {
        rate[t] = share[t] / std::max(seconds[t], floorSeconds);
        total += rate[t];
    }
    if (!(total > 0) || !std::isfinite(total)) return share;
    std::vector<double> out(threads);
    for (std::size_t t = 0; t < threads; ++t) out[t] = (1.0 - gain) * share[t] + gain * rate[t] / total;
    // Normalise with no share below `lowest`: the shares under it are held at it and the others
    // scaled to the rest (holding one can push another under: at most `threads` rounds).
    const double lowest = std::min(minShare, 1.0) / double(threads);
    std::vector<char> held(threads, 0);
    for (std::size_t round = 0; round <= threads; ++round) {
        double freeSum = 0.0, heldSum = 0.0;
        for (std::size_t t = 0; t < threads; ++t) (held[t] ? heldSum : freeSum) += held[t] ? lowest : out[t];
        const double scale = freeSum > 0 ? (1.0 - heldSum) / freeSum : 0.0;
        bool more = false;
        for (std::size_t t = 0; t < threads; ++t) {
            if (!held[t] && out[t] * scale < lowest) held[t] = more = true;
        }
        if (!more) {
            for (std::size_t t = 0; t < threads; ++t) out[t] = held[t] ? lowest : out[t] * scale;
            break;
        }
    }
    return out;
}

std::size_t ThreadBalance::blockStart(const std::vector<double>& share, std::size_t t, std::size_t n)
{
    if (t == 0) return 0;
    if (t >= share.size()) return n;
    double cumulative = 0.0;
    for (std::size_t k = 0; k < t; ++k) cumulative += share[k];
    return std::min(n, std::size_t(std::llround(cumulative * double(n))));
}

ThreadBalance::Block ThreadBalance::begin(std::size_t n) const
{
    Block b{0, n, 0, 1, {}};
#ifdef _OPENMP
    b.threads = omp_get_num_threads();
    b.thread = omp_get_thread_num();
#endif
    if (b.threads == 1) return b;
    const std::size_t t = std::size_t(b.thread), threads = std::size_t(b.threads);
    if (share_.size() == threads) {
        b.first = blockStart(share_, t, n);
        b.last = blockStart(share_, t + 1, n);
    } else { // no shares for this team size yet: equal blocks
        b.first = n * t / threads;
        b.last = n * (t + 1) / threads;
    }
    b.start = std::chrono::steady_clock::now();
    return b;
}

void ThreadBalance::end(const Block& b)
{
    if (b.threads == 1 || b.threads > maxTimedThreads) return;
    seconds_[std::size_t(b.thread)] = std::chrono::duration<double>(std::chrono::steady_clock::now() - b.start).count();
    if (b.thread == 0) team_ = b.threads;
}

void ThreadBalance::update()
{
    if (team_ > 1) {
        const std::size_t threads = std::size_t(team_);
        if (share_.size() != threads) share_.assign(threads, 1.0 / double(threads));
        share_ = rebalanced(share_, std::vector<double>(seconds_.begin(), seconds_.begin() + team_));
    }
    team_ = 0;
}

} // namespace sph
