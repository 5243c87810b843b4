// WcsphSolver's pairs of a step: the Verlet candidates within the kernel radius (count, prefix sum,
// fill, or recomputed per target), their geometry, kernel values and volumes, the per-target sums
// (kernel sum, neighbour count, the correction's moments, the free-surface indicator), and the
// correction's operators or weights built from them.
#include "sph/physics/WcsphSolver.hpp"

#include "core/ThreadBlocks.hpp"
#include "corrections/LocalApproximations.hpp"
#include "physics/WcsphPairViews.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

using wcsph::forPairBlocks;
using wcsph::pairBlock;
using wcsph::pairBlocks;

template <int Dim>
void WcsphSolver<Dim>::preparePasses()
{
    // Every thread of a region, after the source arrays and a barrier: the wall pressure, then
    // this step's pairs (the candidates of the Verlet list within the kernel radius: a count
    // pass, a prefix sum, a fill pass), with their geometry, volumes and kernel values.
    if (s_.wall.size() > 0) {
        wallBalance_.share(pairBlocks(wallList_.offsets),
                           [&](std::size_t first, std::size_t count) { wallPressurePass(first, count); });
    }
    if (recompute_) {
        // No pair list to size: each target's pairs come from the Verlet list in every pass.
#pragma omp barrier // the walls' sources for the fill's volumes
        // (A halo's walls from their owners, on the master thread: the single's barrier follows.)
        if (halo_) {
#pragma omp master
            fillHaloWalls();
        }
#pragma omp single
        sizePairs();
        fillBalance_.share(nt_, [&](std::size_t first, std::size_t count) { fillTargets(first, count); });
        return;
    }
    // (No barrier: the count reads only the positions.) Lean, the fill needs no count: each block
    // of targets keeps its pairs in the block's share of the Verlet list's slots.
    if (!lean_) countBalance_.share(nt_, [&](std::size_t first, std::size_t count) { countPairsPass(first, count); });
#pragma omp barrier // every target's count, and the walls' sources for the fill's volumes
    if (halo_) {
#pragma omp master
        fillHaloWalls();
    }
#pragma omp single
    sizePairs();
    fillBalance_.share(pairBlocks(verletFluid_.offsets),
                       [&](std::size_t first, std::size_t count) { fillPairsPass(first, count); });
}

template <int Dim>
void WcsphSolver<Dim>::correct()
{
    // One thread (the correction's loop is a region of its own): the correction's operators or
    // weights from this step's pairs, and the fallback levels.
    auto& level = s_.fluid.integer("fallbackLevel");
    if (corrected_) {
        // The compact operators when the model has them (no per-pair weights to store and read),
        // else the weights (discontinuity-aware models, plugins).
        // (Recomputing, the fill has built the operators already.)
        operators_ = recompute_ || correction_->computeOperators(pairs_, ops_);
        if (!operators_) correction_->compute(pairs_, weights_);
        if (operators_ && settings_.plainBelowLambda > 0) plainAtFreeSurface();
        momentSums_ = operators_ && ops_.usesMomentSums();
        if (!operators_ && settings_.form != WcsphSettings::Form::NonConservative) buildReversePairs();
        const std::vector<int>& l = operators_ ? ops_.level : weights_.level;
        std::copy(l.begin(), l.end(), level.begin());
    } else {
        std::fill(level.begin(), level.end(), 0);
    }
}

template <int Dim>
void WcsphSolver<Dim>::countPairsPass(std::size_t first, std::size_t count)
{
    // Each target's candidates within the kernel radius (offsets[i + 1]; sizePairs sums them).
    const Real radius2 = radius_ * radius_;
    auto& offsets = fluidList_.offsets;
    for (std::size_t ii = first; ii < first + count; ++ii) {
        const Vec<Dim> xi = x_[ii];
        pairs_.x[ii] = xi; // the targets' positions, for the correction
        Index n = 0;
        for (Index k = verletFluid_.offsets[ii]; k < verletFluid_.offsets[ii + 1]; ++k) {
            n += image(x_[std::size_t(verletFluid_.neighbours[std::size_t(k)])] - xi).squaredNorm() < radius2;
        }
        offsets[ii + 1] = n;
    }
}

template <int Dim>
bool WcsphSolver<Dim>::needsIndicators() const
{
    // Marrone's indicator, once a step, for plainAtFreeSurface and the shifting model.
    return (corrected_ && settings_.plainBelowLambda > 0) || shiftingActive();
}

template <int Dim>
void WcsphSolver<Dim>::sizePairs()
{
    // One thread, between the count and the fill: the prefix sum of the counts (serial, in
    // index order) and the sizes of the pair arrays.
    const std::size_t nf = s_.fluid.size(), nt = nt_;
    countedPairs_ = 0;
    if (!recompute_) {
        pairs_.h.resize(nt, h_);
        auto& offsets = fluidList_.offsets;
        if (!lean_) {
            for (std::size_t i = 0; i < nt; ++i) offsets[i + 1] += offsets[i];
        } else {
            pairBegin_.resize(nt);
            pairEnd_.resize(nt);
        }
        // Lean: as many slots as Verlet candidates (target i's pairs from pairBegin_[i] on).
        const std::size_t np = lean_ ? verletFluid_.pairs() : std::size_t(offsets[nt]);
        fluidList_.neighbours.resize(np);
        pairs_.list = &fluidList_;
        pairs_.W.resize(np);
        gradFactor_.resize(np);
        if (lean_) { // (their memory back to the system)
            std::vector<Index>().swap(pairs_.self);
            std::vector<Vec<Dim>>().swap(pairs_.dx);
            std::vector<Real>().swap(pairs_.V);
            std::vector<Vec<Dim>>().swap(pairs_.gradW);
        } else {
            pairs_.self.resize(nt);
            pairs_.dx.resize(np);
            pairs_.V.resize(np);
            pairs_.gradW.resize(np);
        }
    }
    // The moment sums for a matrix correction, and for shifting's free-surface test (stored);
    // recomputing, the fill builds the operators from each block's sums.
    if (!recompute_ && (corrected_ || shiftingActive())) pairs_.moments.resize(nt);
    else pairs_.moments.clear();
    if (recompute_ && corrected_) ops_.resize(nt);
    if (needsIndicators()) indicator_.resize(nt);
    else indicator_.clear();
    if (viscosityRenormalised()) viscousScale_.resize(nf); // a halo's from their owners
    else viscousScale_.clear();
}

template <int Dim>
void WcsphSolver<Dim>::fillPairsPass(std::size_t firstBlock, std::size_t blocks)
{
    // grad_i W_ij = W'(r) (x_i - x_j) / r = -W'(r) d_ij / r; with it the kernel sum
    // sum_j W_ij V_j (about 1 in the bulk, about 0.5 at a free surface, small for splash
    // particles: field `kernelSum`) and the neighbour count (field `neighbours`, self and walls
    // included) that the density guard uses to tell splashes from the bulk.
    // With a matrix correction, also the per-target sums its matrices are built from
    // (PairMoments), while the pair data is in cache, instead of a second pass in the correction,
    // and from them Marrone's free-surface indicator where it is needed.
    // The fill, the kernel and the sums a block of targets at a time: one batched kernel call
    // per block, and the block's pairs are still in cache for the sums. (As three regions of
    // their own they cost two more fork/joins a step, and the pair arrays went through memory
    // three times.) The distances and W' live only as long as their block.
    // (Writing straight into the pair arrays, with a branch on the distance: gathering each
    // target's candidates without one first, as pairsOf does, was 10% slower on 2 threads, where
    // this pass waits on memory.)
    // Lean (lean_), the block's d, V and grad W live only as long as the block too (the rate
    // passes form them again from the positions and volumes), and the block's pairs go to the
    // first slots of its Verlet candidates' range, each target's from pairBegin_ to pairEnd_, so
    // no count pass is needed to place them.
    const Real radius2 = radius_ * radius_;
    const bool lean = lean_;
    const auto& offsets = lean ? verletFluid_.offsets : fluidList_.offsets;
    std::vector<Vec<Dim>> blockDx, blockGradW;
    std::vector<Real> blockV;
    std::size_t counted = 0;
    forPairBlocks(offsets, firstBlock, blocks,
                  [&](std::size_t i0, std::size_t i1, std::size_t k0, std::size_t k1, std::vector<Real>& r,
                      std::vector<Real>& dWdr) {
        // Pair kk's d, V and grad W at [kk - k0]: the stored arrays, or lean the block's scratch.
        if (lean) {
            blockDx.resize(k1 - k0);
            blockGradW.resize(k1 - k0);
            blockV.resize(k1 - k0);
        }
        Vec<Dim>* const dx = lean ? blockDx.data() : pairs_.dx.data() + k0;
        Real* const V = lean ? blockV.data() : pairs_.V.data() + k0;
        Vec<Dim>* const gradW = lean ? blockGradW.data() : pairs_.gradW.data() + k0;
        std::size_t kk = k0;
        for (std::size_t ii = i0; ii < i1; ++ii) {
            const Vec<Dim> xi = x_[ii];
            if (!lean) pairs_.self[ii] = -1;
            if (lean) pairBegin_[ii] = Index(kk);
            for (Index c = verletFluid_.offsets[ii]; c < verletFluid_.offsets[ii + 1]; ++c) {
                const std::int32_t jj = verletFluid_.neighbours[std::size_t(c)];
                const std::size_t j = std::size_t(jj);
                const Vec<Dim> d = image(x_[j] - xi);
                const Real r2 = d.squaredNorm();
                if (!(r2 < radius2)) continue;
                fluidList_.neighbours[kk] = jj;
                dx[kk - k0] = d;
                V[kk - k0] = vol_[j];
                r[kk - k0] = std::sqrt(r2);
                if (!lean && j == ii) pairs_.self[ii] = Index(kk);
                ++kk;
            }
            if (lean) pairEnd_[ii] = Index(kk);
        }
        const std::size_t kEnd = kk; // k1, unless lean
        counted += kEnd - k0;
        kernel_->evaluateUniform(kEnd - k0, r.data(), h_, pairs_.W.data() + k0, dWdr.data());
        for (std::size_t kk = k0; kk < kEnd; ++kk) {
            const Real rk = r[kk - k0];
            const Real g = rk > 0 ? -dWdr[kk - k0] / rk : 0.0;
            gradFactor_[kk] = g;
            gradW[kk - k0] = g * dx[kk - k0];
        }
        PairMoments<Dim>* const moments = pairs_.moments.empty() ? nullptr : pairs_.moments.data();
        for (std::size_t ii = i0; ii < i1; ++ii) {
            const std::size_t a = std::size_t(lean ? pairBegin_[ii] : offsets[ii]);
            const std::size_t n = std::size_t(lean ? pairEnd_[ii] : offsets[ii + 1]) - a;
            const TargetPairs tp{a, n, fluidList_.neighbours.data() + a, dx + (a - k0), pairs_.W.data() + a,
                                 V + (a - k0), gradW + (a - k0), gradFactor_.data() + a};
            targetSums(ii, tp, moments ? moments + ii : nullptr);
        }
    });
#pragma omp atomic
    countedPairs_ += counted;
}

template <int Dim>
void WcsphSolver<Dim>::fillTargets(std::size_t first, std::size_t count)
{
    // fillPairsPass's sums with pairData recomputed: each target's pairs from pairsOf, and the
    // correction's operators a block of pairBlock targets at a time from the block's moments,
    // which live only as long as the block (208 bytes a particle in 3D, stored).
    PairScratch scratch;
    PairData<Dim> block;
    block.momentsOnly = true;
    GradientOperators<Dim> blockOps;
    std::size_t pairs = 0, fallbacks = 0;
    for (std::size_t b0 = first; b0 < first + count; b0 += std::size_t(pairBlock)) {
        const std::size_t n = std::min(std::size_t(pairBlock), first + count - b0);
        block.moments.resize(n);
        block.h.assign(n, h_);
        for (std::size_t q = 0; q < n; ++q) {
            const TargetPairs tp = pairsOf(b0 + q, scratch);
            targetSums(b0 + q, tp, corrected_ ? &block.moments[q] : nullptr);
            pairs += tp.count;
        }
        if (!corrected_) continue;
        correction_->computeOperators(block, blockOps);
        std::copy(blockOps.G.begin(), blockOps.G.end(), ops_.G.begin() + std::ptrdiff_t(b0));
        std::copy(blockOps.level.begin(), blockOps.level.end(), ops_.level.begin() + std::ptrdiff_t(b0));
        fallbacks += blockOps.fallbacks;
    }
#pragma omp atomic
    countedPairs_ += pairs;
#pragma omp atomic
    ops_.fallbacks += fallbacks;
}

template <int Dim>
void WcsphSolver<Dim>::targetSums(std::size_t ii, const TargetPairs& tp, PairMoments<Dim>* out)
{
    // The kernel sum, the neighbour count, the viscosity's scale, the moments (into *out, if
    // given; KGF's second moment only where the correction reads it) and the indicator of
    // target ii (see fillPairsPass).
    Real sum = 0.0;
    PairMoments<Dim> m;
    const bool moments = out != nullptr;
    if (moments && secondMoments_) {
        for (std::size_t q = 0; q < tp.count; ++q) {
            sum += tp.W[q] * tp.V[q];
            m.template add<true>(tp.W[q], tp.V[q], tp.gradW[q], tp.dx[q]);
        }
    } else if (moments) {
        if constexpr (Dim == 3) {
            // FPM's sums as one rank-one update a pair, M += psi phi^T with psi = (W V, V grad W)
            // and phi = (1, d): a 4 x 4 matrix, a column a vector register with AVX
            // (PairMoments::add's 3-vectors take scalar operations). Each sum is add's sequence
            // of the same products.
            using Vec4 = Eigen::Matrix<Real, 4, 1>;
            Eigen::Matrix<Real, 4, 4> M = Eigen::Matrix<Real, 4, 4>::Zero();
            int count = 0;
            for (std::size_t q = 0; q < tp.count; ++q) {
                const Real V = tp.V[q], wv = tp.W[q] * V;
                const Vec<3>& g = tp.gradW[q];
                const Vec<3>& d = tp.dx[q];
                const Vec4 psi(wv, V * g[0], V * g[1], V * g[2]);
                M.col(0) += psi;
                M.col(1) += psi * d[0];
                M.col(2) += psi * d[1];
                M.col(3) += psi * d[2];
                count += wv > 0.0 ? 1 : 0;
            }
            m.count = count;
            m.sumWV = M(0, 0);
            m.sumWVd = M.row(0).template tail<3>().transpose();
            m.sumVgradW = M.col(0).template tail<3>();
            m.sumVgradWd = M.template bottomRightCorner<3, 3>();
            sum = M(0, 0); // the kernel sum is sum W V
        } else {
            for (std::size_t q = 0; q < tp.count; ++q) {
                sum += tp.W[q] * tp.V[q];
                m.template add<false>(tp.W[q], tp.V[q], tp.gradW[q], tp.dx[q]);
            }
        }
    } else {
        for (std::size_t q = 0; q < tp.count; ++q) sum += tp.W[q] * tp.V[q];
    }
    (*kernelSum_)[ii] = sum;
    (*neighbourCount_)[ii] = int(tp.count);
    if (!viscousScale_.empty()) {
        // Dim / sum_j V_j d_ij . grad_i W_ij: 1 for the continuous kernel.
        Real trace = 0.0;
        for (std::size_t q = 0; q < tp.count; ++q) trace += tp.V[q] * tp.gradW[q].dot(tp.dx[q]);
        viscousScale_[ii] = trace > 0 ? Real(Dim) / trace : 1.0;
    }
    if (!moments) return;
    *out = m;
    // From the stored copy: passing m itself would take its address, which kept it out of
    // registers in the pair loop above (20% more instructions in this pass).
    if (!indicator_.empty()) indicator_[ii] = freeSurfaceIndicator(*out);
}

template <int Dim>
void WcsphSolver<Dim>::plainAtFreeSurface()
{
    // Particles on the free surface (Marrone's indicator below plainBelowLambda) take plain
    // SPH's operator, sum_j V_j grad W_ij (f_j - f_i): a corrected divergence there reads the
    // one-sided support of a thinning sheet as expansion (densities below the guard band in the
    // run-up). The conservative forms stay conservative with any mix of operators.
    const Real threshold = settings_.plainBelowLambda;
    inThreadBlocks(nt_, parallelThreshold, [&](std::size_t first, std::size_t count) {
        for (std::size_t i = first; i < first + count; ++i) {
            if (!(indicator_[i] < threshold)) continue;
            local::sphWeights(pairs_, i, AllPairs{}, ops_);
            ops_.level[i] = 2;
        }
    });
}

template <int Dim>
void WcsphSolver<Dim>::buildReversePairs()
{
    // reverse_[k] is the pair (j, i) of pair k = (i, j) between fluid particles (rows ascending);
    // wall sources have none (-1).
    const auto& list = fluidList_;
    const std::size_t nf = s_.fluid.size();
    reverse_.resize(list.pairs());
    const Index nfi = Index(nf);
#pragma omp parallel for schedule(static) if (nfi >= parallelThreshold)
    for (Index i = 0; i < nfi; ++i) {
        for (Index k = list.offsets[std::size_t(i)]; k < list.offsets[std::size_t(i) + 1]; ++k) {
            const std::size_t j = std::size_t(list.neighbours[std::size_t(k)]);
            if (j >= nf) {
                reverse_[std::size_t(k)] = -1;
                continue;
            }
            const std::int32_t* first = list.begin(j);
            const std::int32_t* it = std::lower_bound(first, list.end(j), std::int32_t(i));
            reverse_[std::size_t(k)] = list.offsets[j] + Index(it - first);
        }
    }
}

// The entry points for the dimensions that WcsphSolver.cpp instantiates (the passes they call
// are instantiated with them).
template void WcsphSolver<1>::preparePasses();
template void WcsphSolver<2>::preparePasses();
template void WcsphSolver<3>::preparePasses();
template void WcsphSolver<1>::correct();
template void WcsphSolver<2>::correct();
template void WcsphSolver<3>::correct();

} // namespace sph
