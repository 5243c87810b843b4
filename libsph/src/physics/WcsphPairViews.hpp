#pragma once
// What the pair passes of WcsphSolver share (WcsphPairs.cpp, WcsphWalls.cpp, WcsphRates.cpp):
// the blocks of targets that the pair-building passes work in, and the views of a target's pairs,
// stored or recomputed. Internal to libsph.
#include "sph/physics/WcsphSolver.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sph {

namespace wcsph {

// Targets per block in the pair-building loops: a block's pairs (~25 a target) stay in cache
// between the passes over them (the fill, the batched kernel call, the sums).
inline constexpr Index pairBlock = 64;

// The blocks of pairBlock targets of a pair list (CSR offsets): the units that the pair-building
// passes share out between the threads. They do not depend on the thread count.
inline std::size_t pairBlocks(const std::vector<Index>& offsets)
{
    const std::size_t targets = offsets.empty() ? 0 : offsets.size() - 1;
    return (targets + std::size_t(pairBlock) - 1) / std::size_t(pairBlock);
}

// body(i0, i1, k0, k1, a, b) for the blocks [firstBlock, firstBlock + blocks) of a pair list:
// targets [i0, i1) with pairs [k0, k1); a and b are the calling thread's scratch arrays, sized
// k1 - k0 and kept between its blocks, for values that live only as long as the block
// (distances, kernel values).
template <class Body>
void forPairBlocks(const std::vector<Index>& offsets, std::size_t firstBlock, std::size_t blocks, const Body& body)
{
    const std::size_t targets = offsets.empty() ? 0 : offsets.size() - 1;
    std::vector<Real> a, b;
    for (std::size_t block = firstBlock; block < firstBlock + blocks; ++block) {
        const std::size_t i0 = block * std::size_t(pairBlock);
        const std::size_t i1 = std::min(targets, i0 + std::size_t(pairBlock));
        const std::size_t k0 = std::size_t(offsets[i0]), k1 = std::size_t(offsets[i1]);
        a.resize(k1 - k0);
        b.resize(k1 - k0);
        body(i0, i1, k0, k1, a, b);
    }
}

} // namespace wcsph

// The views of target i's pairs (see TargetPairs): the stored arrays (without dx, V and gradW
// when lean_) ...
template <int Dim>
inline typename WcsphSolver<Dim>::TargetPairs WcsphSolver<Dim>::storedPairs(std::size_t i) const
{
    if (lean_) {
        const std::size_t k0 = std::size_t(pairBegin_[i]), k1 = std::size_t(pairEnd_[i]);
        return {k0, k1 - k0, fluidList_.neighbours.data() + k0, nullptr, pairs_.W.data() + k0, nullptr, nullptr,
                gradFactor_.data() + k0};
    }
    const std::size_t k0 = std::size_t(fluidList_.offsets[i]), k1 = std::size_t(fluidList_.offsets[i + 1]);
    return {k0, k1 - k0, fluidList_.neighbours.data() + k0, pairs_.dx.data() + k0, pairs_.W.data() + k0,
            pairs_.V.data() + k0, pairs_.gradW.data() + k0, gradFactor_.data() + k0};
}

// Target i's Verlet candidates within the kernel radius, in their order: sources into s.j, d_ij
// into s.dx, r^2 into s.r; returns their count.
template <int Dim>
inline std::size_t WcsphSolver<Dim>::candidatesWithin(std::size_t i, PairScratch& s) const
{
    const Real radius2 = radius_ * radius_;
    const Index c0 = verletFluid_.offsets[i], c1 = verletFluid_.offsets[i + 1];
    const std::size_t candidates = std::size_t(c1 - c0);
    if (s.j.size() < candidates) {
        s.j.resize(candidates);
        s.dx.resize(candidates);
        s.gradW.resize(candidates);
        s.r.resize(candidates);
        s.W.resize(candidates);
        s.dWdr.resize(candidates);
        s.V.resize(candidates);
    }
    const Vec<Dim> xi = x_[i];
    const std::int32_t* const candidate = verletFluid_.neighbours.data();
    const Vec<Dim>* const x = x_.data();
    std::size_t n = 0;
    for (Index c = c0; c < c1; ++c) {
        // Written whether or not the pair is in: no branch to mispredict on the distance (a
        // tenth of the candidates are out, at random).
        const std::int32_t jj = candidate[std::size_t(c)];
        const Vec<Dim> d = image(x[std::size_t(jj)] - xi);
        const Real r2 = d.squaredNorm();
        s.j[n] = jj;
        s.dx[n] = d;
        s.r[n] = r2;
        n += r2 < radius2 ? 1 : 0;
    }
    return n;
}

// ... or, recomputing, the candidates within the kernel radius with the same arithmetic as
// fillPairsPass (the same pairs in the same order, bit for bit the same numbers).
template <int Dim>
inline typename WcsphSolver<Dim>::TargetPairs WcsphSolver<Dim>::pairsOf(std::size_t i, PairScratch& s) const
{
    if (!recompute_) return storedPairs(i);
    const std::size_t n = candidatesWithin(i, s);
    // Loops of one operation each, which vectorise (the square roots and divisions dominate).
    Real* const r = s.r.data();
    Real* const dWdr = s.dWdr.data();
    for (std::size_t q = 0; q < n; ++q) r[q] = std::sqrt(r[q]);
    for (std::size_t q = 0; q < n; ++q) s.V[q] = vol_[std::size_t(s.j[q])];
    kernel_->evaluateUniform(n, r, h_, s.W.data(), dWdr);
    for (std::size_t q = 0; q < n; ++q) dWdr[q] = r[q] > 0 ? -dWdr[q] / r[q] : 0.0; // grad W = this d
    for (std::size_t q = 0; q < n; ++q) s.gradW[q] = dWdr[q] * s.dx[q];
    return {0, n, s.j.data(), s.dx.data(), s.W.data(), s.V.data(), s.gradW.data(), dWdr};
}

} // namespace sph
