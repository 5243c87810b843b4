// Pair data for the corrections (methods.md §2): per pair d_ij = x_j - x_i, W_ij, grad_i W_ij
// and V_j, aligned with the CSR neighbour list; and the operators that apply the weights.
// The smoothing length of pair (i, j) is h_i (PairSmoothing::Gather, the seed paper's 1D tests)
// or (h_i + h_j)/2 (Average, the flow solvers). grad_i W_ij = W'(r) (x_i - x_j)/r, 0 for r = 0.
// Kernel values come from batched Kernel::evaluate calls, one per thread over a contiguous block
// of pairs (one virtual call per thread, never per pair). Reads no keywords.
#include "sph/corrections/PairData.hpp"

#include "core/ThreadBlocks.hpp"
#include "sph/core/Error.hpp"

#include <algorithm>
#include <string>

namespace sph {

namespace {


// Scratch for the batched kernel call, kept between steps by the calling thread.
struct KernelScratch {
    std::vector<Real> r, h, dWdr;
};

// Index of the self pair (i, i) in i's ascending neighbour range, or -1.
Index findSelf(const NeighbourList& list, std::size_t i)
{
    const std::int32_t* first = list.begin(i);
    const std::int32_t* last = list.end(i);
    const std::int32_t* it = std::lower_bound(first, last, std::int32_t(i));
    return it != last && *it == std::int32_t(i) ? Index(it - list.neighbours.data()) : -1;
}

} // namespace

void evaluateKernel(const Kernel& kernel, std::size_t n, const Real* r, const Real* h, Real* W, Real* dWdr)
{
    inThreadBlocks(n, parallelThreshold, [&](std::size_t first, std::size_t count) {
        kernel.evaluate(count, r + first, h + first, W ? W + first : nullptr, dWdr ? dWdr + first : nullptr);
    });
}

void evaluateKernel(const Kernel& kernel, std::size_t n, const Real* r, Real h, Real* W, Real* dWdr)
{
    inThreadBlocks(n, parallelThreshold, [&](std::size_t first, std::size_t count) {
        kernel.evaluateUniform(count, r + first, h, W ? W + first : nullptr, dWdr ? dWdr + first : nullptr);
    });
}

template <int Dim>
void buildPairData(const Kernel& kernel, const std::vector<Vec<Dim>>& positions,
                   const std::vector<Real>& volume, const std::vector<Real>& h,
                   const NeighbourList& list, PairSmoothing smoothing, bool withGradient,
                   PairData<Dim>& out)
{
    const std::size_t n = list.size();
    if (kernel.dim() != Dim) {
        throw Error("buildPairData: a " + std::to_string(kernel.dim()) + "D kernel for "
                    + std::to_string(Dim) + "D particles");
    }
    if (positions.size() != n || volume.size() != n || h.size() != n) {
        throw Error("buildPairData: the neighbour list has " + std::to_string(n)
                    + " targets but there are " + std::to_string(positions.size())
                    + " positions, " + std::to_string(volume.size()) + " volumes and "
                    + std::to_string(h.size())
                    + " smoothing lengths (targets and sources must be the same set)");
    }
    const std::size_t np = list.pairs();
    const Index nt = Index(n);

    out.list = &list;
    out.x = positions;
    out.h = h;
    out.self.resize(n);
    out.dx.resize(np);
    out.W.resize(np);
    out.V.resize(np);
    if (withGradient) out.gradW.resize(np);
    else out.gradW.clear();

    static thread_local KernelScratch scratch;
    scratch.r.resize(np);
    scratch.h.resize(np);
    if (withGradient) scratch.dWdr.resize(np);
    Real* r = scratch.r.data();
    Real* hPair = scratch.h.data();

    // Pass 1: geometry, volumes, pair smoothing lengths; the self pair of every target.
    Index missingSelf = nt; // smallest target without itself in its list
#pragma omp parallel for schedule(static) reduction(min : missingSelf) if (nt >= parallelThreshold)
    for (Index i = 0; i < nt; ++i) {
        const std::size_t iu = std::size_t(i);
        const Index self = findSelf(list, iu);
        if (self < 0) missingSelf = std::min(missingSelf, i);
        out.self[iu] = self;
        const Vec<Dim> xi = positions[iu];
        const Real hi = h[iu];
        for (Index k = list.offsets[iu]; k < list.offsets[iu + 1]; ++k) {
            const std::size_t j = std::size_t(list.neighbours[std::size_t(k)]);
            const Vec<Dim> d = positions[j] - xi;
            out.dx[std::size_t(k)] = d;
            out.V[std::size_t(k)] = volume[j];
            r[k] = d.norm();
            hPair[k] = smoothing == PairSmoothing::Gather ? hi : 0.5 * (hi + h[j]);
        }
    }
    if (missingSelf < nt) {
        throw Error("buildPairData: the neighbour list of particle " + std::to_string(missingSelf)
                    + " does not contain the particle itself; the corrections fold difference"
                      " forms into the self pair, so targets and sources must be the same set");
    }

    // Pass 2: kernel values, one batched call per thread over its block of pairs.
    Real* dWdr = withGradient ? scratch.dWdr.data() : nullptr;
    evaluateKernel(kernel, np, r, hPair, out.W.data(), dWdr);

    // Pass 3: grad_i W_ij = W'(r) (x_i - x_j) / r = -W'(r) d_ij / r.
    if (withGradient) {
        const Index npi = Index(np);
#pragma omp parallel for schedule(static) if (npi >= parallelThreshold)
        for (Index k = 0; k < npi; ++k) {
            const std::size_t ku = std::size_t(k);
            out.gradW[ku] = r[k] > 0.0 ? Vec<Dim>(out.dx[ku] * (-dWdr[k] / r[k]))
                                       : Vec<Dim>::Zero();
        }
    }
}

namespace {

void checkField(const NeighbourList& list, std::size_t fieldSize, std::size_t pairs,
                const char* op)
{
    if (fieldSize != list.size()) {
        throw Error(std::string(op) + ": the field has " + std::to_string(fieldSize)
                    + " values for " + std::to_string(list.size()) + " particles");
    }
    if (pairs != list.pairs()) {
        throw Error(std::string(op) + ": the weights have " + std::to_string(pairs)
                    + " pairs, the neighbour list " + std::to_string(list.pairs())
                    + " (recompute them after the neighbour search)");
    }
}

} // namespace

template <int Dim>
void interpolate(const NeighbourList& list, const Weights<Dim>& w, const std::vector<Real>& f,
                 std::vector<Real>& out)
{
    checkField(list, f.size(), w.a.size(), "interpolate");
    const Index n = Index(list.size());
    out.resize(list.size());
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) {
        Real s = 0.0;
        for (Index k = list.offsets[std::size_t(i)]; k < list.offsets[std::size_t(i) + 1]; ++k) {
            s += w.a[std::size_t(k)] * f[std::size_t(list.neighbours[std::size_t(k)])];
        }
        out[std::size_t(i)] = s;
    }
}

template <int Dim>
void gradient(const NeighbourList& list, const Weights<Dim>& w, const std::vector<Real>& f,
              std::vector<Vec<Dim>>& out)
{
    checkField(list, f.size(), w.b.size(), "gradient");
    const Index n = Index(list.size());
    out.resize(list.size());
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) {
        Vec<Dim> s = Vec<Dim>::Zero();
        for (Index k = list.offsets[std::size_t(i)]; k < list.offsets[std::size_t(i) + 1]; ++k) {
            s += w.b[std::size_t(k)] * f[std::size_t(list.neighbours[std::size_t(k)])];
        }
        out[std::size_t(i)] = s;
    }
}

template <int Dim>
void divergence(const NeighbourList& list, const Weights<Dim>& w, const std::vector<Vec<Dim>>& v,
                std::vector<Real>& out)
{
    checkField(list, v.size(), w.b.size(), "divergence");
    const Index n = Index(list.size());
    out.resize(list.size());
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) {
        Real s = 0.0;
        for (Index k = list.offsets[std::size_t(i)]; k < list.offsets[std::size_t(i) + 1]; ++k) {
            s += w.b[std::size_t(k)].dot(v[std::size_t(list.neighbours[std::size_t(k)])]);
        }
        out[std::size_t(i)] = s;
    }
}

template <int Dim>
void gradient(const PairData<Dim>& p, const GradientOperators<Dim>& ops, const std::vector<Real>& f,
              std::vector<Vec<Dim>>& out)
{
    const NeighbourList& list = *p.list;
    checkField(list, f.size(), p.W.size(), "gradient");
    if (ops.G.size() != list.size() || p.gradW.size() != p.W.size()) {
        throw Error("gradient: the operators or the kernel gradients do not match the pair data");
    }
    const Index n = Index(list.size());
    out.resize(list.size());
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) {
        const std::size_t ii = std::size_t(i);
        typename GradientOperators<Dim>::Sums s = GradientOperators<Dim>::Sums::Zero();
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) {
            const std::size_t kk = std::size_t(k);
            const Real df = f[std::size_t(list.neighbours[kk])] - f[ii];
            s += df * GradientOperators<Dim>::terms(p.W[kk], p.V[kk], p.gradW[kk], p.dx[kk]);
        }
        out[ii] = ops.G[ii] * s;
    }
}

template <int Dim>
void accumulateMoments(PairData<Dim>& p)
{
    const Index n = Index(p.targets());
    p.moments.assign(std::size_t(n), PairMoments<Dim>{});
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) {
        PairMoments<Dim>& m = p.moments[std::size_t(i)];
        for (Index k = p.list->offsets[std::size_t(i)]; k < p.list->offsets[std::size_t(i) + 1]; ++k) {
            const std::size_t kk = std::size_t(k);
            m.add(p.W[kk], p.V[kk], p.gradW.empty() ? Vec<Dim>::Zero() : p.gradW[kk], p.dx[kk]);
        }
    }
}

template SPH_EXPORT void buildPairData<1>(const Kernel&, const std::vector<Vec<1>>&,
                                          const std::vector<Real>&, const std::vector<Real>&,
                                          const NeighbourList&, PairSmoothing, bool, PairData<1>&);
template SPH_EXPORT void buildPairData<2>(const Kernel&, const std::vector<Vec<2>>&,
                                          const std::vector<Real>&, const std::vector<Real>&,
                                          const NeighbourList&, PairSmoothing, bool, PairData<2>&);
template SPH_EXPORT void buildPairData<3>(const Kernel&, const std::vector<Vec<3>>&,
                                          const std::vector<Real>&, const std::vector<Real>&,
                                          const NeighbourList&, PairSmoothing, bool, PairData<3>&);
template SPH_EXPORT void interpolate<1>(const NeighbourList&, const Weights<1>&,
                                        const std::vector<Real>&, std::vector<Real>&);
template SPH_EXPORT void interpolate<2>(const NeighbourList&, const Weights<2>&,
                                        const std::vector<Real>&, std::vector<Real>&);
template SPH_EXPORT void interpolate<3>(const NeighbourList&, const Weights<3>&,
                                        const std::vector<Real>&, std::vector<Real>&);
template SPH_EXPORT void gradient<1>(const NeighbourList&, const Weights<1>&,
                                     const std::vector<Real>&, std::vector<Vec<1>>&);
template SPH_EXPORT void gradient<2>(const NeighbourList&, const Weights<2>&,
                                     const std::vector<Real>&, std::vector<Vec<2>>&);
template SPH_EXPORT void gradient<3>(const NeighbourList&, const Weights<3>&,
                                     const std::vector<Real>&, std::vector<Vec<3>>&);
template SPH_EXPORT void divergence<1>(const NeighbourList&, const Weights<1>&,
                                       const std::vector<Vec<1>>&, std::vector<Real>&);
template SPH_EXPORT void divergence<2>(const NeighbourList&, const Weights<2>&,
                                       const std::vector<Vec<2>>&, std::vector<Real>&);
template SPH_EXPORT void divergence<3>(const NeighbourList&, const Weights<3>&,
                                       const std::vector<Vec<3>>&, std::vector<Real>&);
template SPH_EXPORT void accumulateMoments<1>(PairData<1>&);
template SPH_EXPORT void accumulateMoments<2>(PairData<2>&);
template SPH_EXPORT void accumulateMoments<3>(PairData<3>&);
template SPH_EXPORT void gradient<1>(const PairData<1>&, const GradientOperators<1>&,
                                     const std::vector<Real>&, std::vector<Vec<1>>&);
template SPH_EXPORT void gradient<2>(const PairData<2>&, const GradientOperators<2>&,
                                     const std::vector<Real>&, std::vector<Vec<2>>&);
template SPH_EXPORT void gradient<3>(const PairData<3>&, const GradientOperators<3>&,
                                     const std::vector<Real>&, std::vector<Vec<3>>&);

} // namespace sph
