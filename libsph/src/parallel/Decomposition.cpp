// Domain decomposition by recursive coordinate bisection or a Morton curve (see
// sph/parallel/Decomposition.hpp).
//
// Both come down to one collective operation: the k-th smallest key over every process, a key
// being (a 64-bit integer, the particle id) compared lexicographically. It is found by bisection
// on each half of the key, one integer reduction (a count) a step: at most 128 reductions a cut,
// exact, and independent of how the particles are spread over the processes. Coordinates become
// keys through their order-preserving 64-bit image.
#include "sph/parallel/Decomposition.hpp"

#include "sph/case/Case.hpp"
#include "sph/core/Dictionary.hpp"
#include "sph/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace sph {

DecompositionSettings readDecomposition(Case& c, int processes)
{
    DecompositionSettings s;
    s.subdomains = processes;
    if (!c.has("system/decomposeParDict")) return s;
    const Dictionary& d = c.dict("system/decomposeParDict");
    s.subdomains = d.getOrDefault<int>("numberOfSubdomains", processes);
    if (s.subdomains != processes) {
        d.error("numberOfSubdomains",
                "numberOfSubdomains " + std::to_string(s.subdomains) + ", but the run has "
                    + std::to_string(processes) + " process" + (processes == 1 ? "" : "es"),
                "run with mpirun -np " + std::to_string(s.subdomains) + ", or set numberOfSubdomains "
                    + std::to_string(processes));
    }
    const std::string method = d.getChoice("method", {"rcb", "sfc"}, "rcb");
    s.method = method == "sfc" ? DecompositionSettings::Method::Sfc : DecompositionSettings::Method::Rcb;
    s.haloSkin = d.getOrDefault<Real>("haloSkin", s.haloSkin);
    if (!(s.haloSkin >= 0) || !std::isfinite(s.haloSkin)) {
        d.error("haloSkin", "haloSkin " + std::to_string(s.haloSkin) + " is not a length",
                "a number of smoothing lengths h, at least 0 (0: a new halo before every step; default 1)");
    }
    s.maxImbalance = d.getOrDefault<Real>("maxImbalance", s.maxImbalance);
    if (!(s.maxImbalance >= 1) || !std::isfinite(s.maxImbalance)) {
        d.error("maxImbalance", "maxImbalance " + std::to_string(s.maxImbalance) + " is below 1",
                "the largest max/mean of the processes' work to accept, at least 1 (default 1.2)");
    }
    d.checkUnknownKeys({});
    return s;
}

namespace {

using Key = std::uint64_t;

// The order-preserving image of a double: a < b exactly when key(a) < key(b) (-0 == +0).
Key orderedKey(Real x)
{
    if (x == 0.0) x = 0.0; // -0
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return (u >> 63) ? ~u : (u | (std::uint64_t(1) << 63));
}

// A group of this process's particles (indices into the keys) that is split collectively.
struct Member {
    Key key;
    std::uint64_t id;
    long long weight;
};

// The weight of the members with (key, id) <= (k, i) over every process.
long long countUpTo(const std::vector<Member>& m, Key k, std::uint64_t i, bool withId, const Communicator& comm)
{
    long long n = 0;
    for (const Member& x : m) n += (withId ? (x.key < k || (x.key == k && x.id <= i)) : x.key <= k) ? x.weight : 0;
    return comm.sum(n);
}

// The (key, id) of the member at which the weight, summed in (key, id) order over every process,
// first exceeds r (0 <= r < the total weight): with unit weights, the member of rank r.
std::pair<Key, std::uint64_t> kthSmallest(const std::vector<Member>& m, long long r, const Communicator& comm)
{
    Key lo = 0, hi = std::numeric_limits<Key>::max();
    while (lo < hi) { // the smallest key with more than r members at or below it
        const Key mid = lo + (hi - lo) / 2;
        if (countUpTo(m, mid, 0, false, comm) > r) hi = mid;
        else lo = mid + 1;
    }
    const Key key = lo;
    std::uint64_t ilo = 0, ihi = std::numeric_limits<std::uint64_t>::max();
    while (ilo < ihi) { // then the id within that key
        const std::uint64_t mid = ilo + (ihi - ilo) / 2;
        if (countUpTo(m, key, mid, true, comm) > r) ihi = mid;
        else ilo = mid + 1;
    }
    return {key, ilo};
}

// The bounding box [lo, hi] of the particles `members` of every process.
template <int Dim>
void globalBox(const std::vector<Vec<Dim>>& x, const std::vector<std::size_t>& members, const Communicator& comm,
               std::vector<Real>& lo, std::vector<Real>& hi)
{
    lo.assign(Dim, std::numeric_limits<Real>::infinity());
    hi.assign(Dim, -std::numeric_limits<Real>::infinity());
    for (std::size_t i : members) {
        for (int d = 0; d < Dim; ++d) {
            lo[std::size_t(d)] = std::min(lo[std::size_t(d)], x[i][d]);
            hi[std::size_t(d)] = std::max(hi[std::size_t(d)], x[i][d]);
        }
    }
    comm.min(lo);
    comm.max(hi);
}

bool below(const Member& x, const std::pair<Key, std::uint64_t>& cut)
{
    return x.key < cut.first || (x.key == cut.first && x.id < cut.second);
}

template <int Dim>
class Bisection {
public:
    Bisection(const std::vector<Vec<Dim>>& x, const std::vector<Index>& ids, const std::vector<long long>& weights,
              std::vector<int>& part, const Communicator& comm)
        : x_(x), ids_(ids), weights_(weights), part_(part), comm_(comm)
    {
    }

    // Splits the particles `members` (local indices) over the subdomains [first, first + count).
    void split(const std::vector<std::size_t>& members, int first, int count)
    {
        if (count == 1) {
            for (std::size_t i : members) part_[i] = first;
            return;
        }
        long long w = 0;
        for (std::size_t i : members) w += weights_[i];
        const long long n = comm_.sum(w);
        const int left = count / 2;
        const long long nLeft = n * left / count;
        // The longest side of the group's bounding box over every process.
        std::vector<Real> lo, hi;
        globalBox(x_, members, comm_, lo, hi);
        int axis = 0;
        for (int d = 1; d < Dim; ++d) {
            if (hi[std::size_t(d)] - lo[std::size_t(d)] > hi[std::size_t(axis)] - lo[std::size_t(axis)]) axis = d;
        }
        std::vector<Member> keys(members.size());
        for (std::size_t k = 0; k < members.size(); ++k) {
            keys[k] = {orderedKey(x_[members[k]][axis]), std::uint64_t(ids_[members[k]]), weights_[members[k]]};
        }
        std::vector<std::size_t> a, b;
        if (nLeft > 0) {
            const auto cut = kthSmallest(keys, nLeft, comm_); // the first of the right-hand side
            for (std::size_t k = 0; k < members.size(); ++k) (below(keys[k], cut) ? a : b).push_back(members[k]);
        } else {
            b = members;
        }
        split(a, first, left);
        split(b, first + left, count - left);
    }

private:
    const std::vector<Vec<Dim>>& x_;
    const std::vector<Index>& ids_;
    const std::vector<long long>& weights_;
    std::vector<int>& part_;
    const Communicator& comm_;
};

// Morton (Z-order) index of a point of the box [lo, hi]: its cell on a 2^bits grid per axis, the
// bits interleaved (bits * Dim <= 63).
template <int Dim>
Key morton(const Vec<Dim>& x, const std::vector<Real>& lo, const std::vector<Real>& hi)
{
    constexpr int bits = 63 / Dim;
    const Real cells = std::ldexp(1.0, bits);
    Key code = 0;
    std::uint64_t q[Dim];
    for (int d = 0; d < Dim; ++d) {
        const Real extent = hi[std::size_t(d)] - lo[std::size_t(d)];
        const Real t = extent > 0 ? (x[d] - lo[std::size_t(d)]) / extent : 0.0;
        q[d] = std::uint64_t(std::min(cells - 1, std::max(0.0, std::floor(t * cells))));
    }
    for (int b = bits - 1; b >= 0; --b) {
        for (int d = 0; d < Dim; ++d) code = (code << 1) | ((q[d] >> b) & 1u);
    }
    return code;
}

} // namespace

template <int Dim>
std::vector<int> decompose(const std::vector<Vec<Dim>>& positions, const std::vector<Index>& ids, int subdomains,
                           DecompositionSettings::Method method, const Communicator& comm)
{
    return decompose<Dim>(positions, ids, std::vector<long long>(positions.size(), 1), subdomains, method, comm);
}

template <int Dim>
std::vector<int> decompose(const std::vector<Vec<Dim>>& positions, const std::vector<Index>& ids,
                           const std::vector<long long>& weights, int subdomains, DecompositionSettings::Method method,
                           const Communicator& comm)
{
    if (subdomains < 1) throw Error("decompose: the number of subdomains must be at least 1");
    if (ids.size() != positions.size() || weights.size() != positions.size()) {
        throw Error("decompose: " + std::to_string(ids.size()) + " ids and " + std::to_string(weights.size())
                    + " weights for " + std::to_string(positions.size()) + " positions");
    }
    for (const Vec<Dim>& x : positions) {
        if (!x.allFinite()) throw Error("decompose: a particle position is not finite");
    }
    for (long long w : weights) {
        if (w < 1) throw Error("decompose: a particle weight is " + std::to_string(w) + " (at least 1)");
    }
    std::vector<int> part(positions.size(), 0);
    std::vector<std::size_t> all(positions.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    if (method == DecompositionSettings::Method::Rcb) {
        Bisection<Dim>(positions, ids, weights, part, comm).split(all, 0, subdomains);
        return part;
    }
    // sfc: the curve's index over the global bounding box, cut at the weight quantiles.
    std::vector<Real> lo, hi;
    globalBox(positions, all, comm, lo, hi);
    std::vector<Member> keys(positions.size());
    long long w = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        keys[i] = {morton<Dim>(positions[i], lo, hi), std::uint64_t(ids[i]), weights[i]};
        w += weights[i];
    }
    const long long n = comm.sum(w);
    for (int p = 1; p < subdomains; ++p) { // the first particle of subdomain p
        const long long first = n * p / subdomains;
        if (first == 0) continue;
        const auto cut = kthSmallest(keys, first, comm);
        for (std::size_t i = 0; i < keys.size(); ++i) part[i] += below(keys[i], cut) ? 0 : 1;
    }
    return part;
}

template SPH_EXPORT std::vector<int> decompose<1>(const std::vector<Vec<1>>&, const std::vector<Index>&, int,
                                                  DecompositionSettings::Method, const Communicator&);
template SPH_EXPORT std::vector<int> decompose<2>(const std::vector<Vec<2>>&, const std::vector<Index>&, int,
                                                  DecompositionSettings::Method, const Communicator&);
template SPH_EXPORT std::vector<int> decompose<3>(const std::vector<Vec<3>>&, const std::vector<Index>&, int,
                                                  DecompositionSettings::Method, const Communicator&);
template SPH_EXPORT std::vector<int> decompose<1>(const std::vector<Vec<1>>&, const std::vector<Index>&,
                                                  const std::vector<long long>&, int, DecompositionSettings::Method,
                                                  const Communicator&);
template SPH_EXPORT std::vector<int> decompose<2>(const std::vector<Vec<2>>&, const std::vector<Index>&,
                                                  const std::vector<long long>&, int, DecompositionSettings::Method,
                                                  const Communicator&);
template SPH_EXPORT std::vector<int> decompose<3>(const std::vector<Vec<3>>&, const std::vector<Index>&,
                                                  const std::vector<long long>&, int, DecompositionSettings::Method,
                                                  const Communicator&);

} // namespace sph
