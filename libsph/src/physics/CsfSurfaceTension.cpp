// Continuum surface force with corrected normals and curvature (`csf`), see CsfSurfaceTension.hpp.
// Keywords: type, sigma, curvature, reliableNormal, freeSurface, maxCurvature, curvatureSmoothing,
// zeroNetForce.
#include "CsfSurfaceTension.hpp"
#include "core/ThreadBlocks.hpp"

#include "sph/core/Error.hpp"

#include "SurfaceFitCurvature.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

namespace {

// The curvature of the parallel curve (surface) `offset` further along the normal: the level sets
// of a normal field are parallel, and kappa(s) = kappa / (1 + kappa s / (d - 1)). An offset
// comparable to 1/kappa (denominator <= 1/2) leaves kappa as it is.
template <int Dim>
Real parallelCurvature(Real kappa, Real offset)
{
    const Real denominator = 1.0 + kappa * offset / Real(std::max(Dim - 1, 1));
    return denominator > 0.5 ? kappa / denominator : kappa;
}

} // namespace

Csf::Csf(const Dictionary& dict, const Dictionary& correction)
    : SurfaceTensionOf(dict), correction_(Correction::New(correction)),
      reliableNormal_(dict.getOrDefault<Real>("reliableNormal", 0.05)),
      freeSurface_(dict.getOrDefault<Real>("freeSurface", 0.9)),
      centroidShift_(correction_->usesMatrices()),
      maxCurvature_(dict.getOrDefault<Real>("maxCurvature", 0.5)),
      smoothing_(dict.getOrDefault<int>("curvatureSmoothing", 0)),
      zeroNetForce_(dict.getOrDefault<bool>("zeroNetForce", true)),
      surfaceFit_(dict.getChoice("curvature", {"divergence", "surfaceFit"}, "divergence") == "surfaceFit")
{
    if (!(maxCurvature_ > 0)) {
        dict.error("maxCurvature", "maxCurvature must be positive: |kappa| h is clipped to it");
    }
    if (smoothing_ < 0) {
        dict.error("curvatureSmoothing", "curvatureSmoothing (passes of the curvature average) must not be negative");
    }
    if (!(reliableNormal_ > 0)) {
        dict.error("reliableNormal", "reliableNormal must be positive: a normal n is reliable where |n| h exceeds it");
    }
    if (!(freeSurface_ > 0 && freeSurface_ < 1)) {
        dict.error("freeSurface", "freeSurface must lie in (0, 1): particles whose kernel sum is below it are on the free surface");
    }
}

template <int Dim>
void Csf::fitCurvature(FluidSystem<Dim>& s, const PairData<Dim>& p)
{
    // Steps 4-5 with `curvature surfaceFit` (SurfaceFitCurvature.hpp): on each free-surface
    // particle with a reliable normal, the curvature of the quadric fitted to the positions of
    // the surface particles of its support; on the other reliable particles (the band below the
    // surface) the kernel-weighted mean of their surface neighbours' curvatures. A surface
    // particle whose neighbours do not determine a quadric (a splash) takes that mean as well;
    // with no fitted neighbour its curvature is 0 (field `curvatureFallback` 1 on both).
    Work<Dim>& w = std::get<Dim - 1>(work_);
    const auto& freeSurface = s.fluid.integer("freeSurface");
    const auto& list = *p.list;
    const std::size_t n = p.targets();
    const Index ni = Index(n);
    w.kappa.assign(n, 0.0);
    w.fitted.assign(n, 0);
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        if (!w.reliable[ii] || !freeSurface[ii]) continue;
        SurfaceFit<Dim> fit(w.unitNormal[ii], p.h[ii]);
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) {
            const std::size_t kk = std::size_t(k);
            const std::size_t j = std::size_t(list.neighbours[kk]);
            if (j == ii || freeSurface[j]) fit.add(p.dx[kk], p.W[kk]);
        }
        Real kappa = 0.0;
        if (fit.curvature(kappa)) {
            // The fit passes through the particles' centres; the surface, where the Laplace
            // jump sits and against which R = sqrt(A / pi) is measured, lies half a spacing
            // further out (the particles' volumes end there, as generateParticles places a
            // block's outer row dx/2 inside its faces). The parallel-surface relation moves kappa
            // there: without it kappa and the Laplace pressure are 1/(2R/dx) too large (+2.2%
            // on the droplet tutorial).
            const Real outwards = 0.5 * std::pow(s.fluid.mass[ii] / s.fluid.density[ii], 1.0 / Dim);
            kappa = parallelCurvature<Dim>(kappa, outwards);
            const Real bound = maxCurvature_ / p.h[ii];
            w.kappa[ii] = std::clamp(kappa, -bound, bound);
            w.fitted[ii] = 1;
        }
    }
    w.smoothed = w.kappa;
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        if (!w.reliable[ii] || w.fitted[ii]) continue;
        Real sum = 0.0, sumW = 0.0;
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) {
            const std::size_t kk = std::size_t(k);
            const std::size_t j = std::size_t(list.neighbours[kk]);
            if (!w.fitted[j]) continue;
            sum += p.W[kk] * w.kappa[j];
            sumW += p.W[kk];
        }
        w.smoothed[ii] = sumW > 0 ? sum / sumW : 0.0;
    }
    std::swap(w.kappa, w.smoothed);
}

template <int Dim>
void Csf::divergenceCurvature(const PairData<Dim>& p)
{
    // Steps 4-5 with `curvature divergence` (the default, the paper's method).
    Work<Dim>& w = std::get<Dim - 1>(work_);
    const auto& list = *p.list;
    const std::size_t n = p.targets();
    const Index ni = Index(n);

    // 4. Curvature: the corrected divergence of n^ over the reliable-normal neighbours only.
    w.keep.resize(p.pairs());
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) {
            const std::size_t j = std::size_t(list.neighbours[std::size_t(k)]);
            w.keep[std::size_t(k)] = (j == ii || (w.reliable[ii] && w.reliable[j])) ? 1 : 0;
        }
    }
    correction_->computeMasked(p, w.keep, w.restricted);

    // 5. kappa, moved from the centroid of the restricted neighbourhood back to x_i.
    w.kappa.assign(n, 0.0);
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        if (!w.reliable[ii]) continue;
        Real div = 0.0, sumW = 0.0;
        Vec<Dim> centroid = Vec<Dim>::Zero();
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) {
            const std::size_t kk = std::size_t(k);
            if (!w.keep[kk]) continue;
            div += w.restricted.b[kk].dot(w.unitNormal[std::size_t(list.neighbours[kk])] - w.unitNormal[ii]);
            const Real wv = p.W[kk] * p.V[kk];
            centroid += wv * p.dx[kk];
            sumW += wv;
        }
        Real kappa = -div;
        // (the shift is > 0 where the centroid lies inside)
        if (centroidShift_ && sumW > 0) kappa = parallelCurvature<Dim>(kappa, w.unitNormal[ii].dot(centroid) / sumW);
        // A resolved curvature is below 1/h; beyond it kappa is the noise of a particle-scale
        // wrinkle or an unresolved corner or jet, whose force would only feed the wrinkle.
        const Real bound = maxCurvature_ / p.h[ii];
        w.kappa[ii] = std::clamp(kappa, -bound, bound);
    }
}

template <int Dim>
void Csf::accelerate(FluidSystem<Dim>& s, const PairData<Dim>& p, std::vector<Vec<Dim>>& acceleration)
{
    Work<Dim>& w = std::get<Dim - 1>(work_);
    auto& f = s.fluid;
    const auto& list = *p.list;
    const std::size_t n = p.targets();
    const Index ni = Index(n);
    w.colour.resize(n);
    w.gradient.resize(n);
    w.unitNormal.resize(n);
    w.reliable.resize(n);
    auto& freeSurface = f.integer("freeSurface");
    auto& normal = f.vector("normal");
    auto& curvature = f.scalar("curvature");
    auto& fallback = f.integer("curvatureFallback");

    if (p.gradW.size() != p.pairs()) {
        throw Error("surfaceTension csf: the pair data carries no kernel gradients (the surface delta needs them)");
    }

    // 1. Smoothed colour and the free surface.
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        Real c = 0.0;
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) c += p.W[std::size_t(k)] * p.V[std::size_t(k)];
        w.colour[ii] = c;
        freeSurface[ii] = c < freeSurface_ ? 1 : 0;
    }

    // 2-3. Normals from the corrected gradient of c~ over the whole neighbourhood; reliability.
    //    Through the correction's compact operators where it has them (built from the moment
    //    sums the solver's pair pass left in p), else through its per-pair weights.
    if (correction_->computeOperators(p, w.ops)) {
        gradient(p, w.ops, w.colour, w.colourGradient);
    } else {
        correction_->compute(p, w.full);
        gradient(list, w.full, w.colour, w.colourGradient);
    }
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        const Vec<Dim> g = w.colourGradient[ii];
        // The colour gradient of the band vanishes where the drop is thinner than the support (a
        // jet or filament: c~ is uniform across it); the exact gradient of c~(x), which sees the
        // empty outside, does not: on free-surface particles it takes over there. (Not in the
        // bulk, where it is the noise of the particle arrangement.)
        Vec<Dim> exact = Vec<Dim>::Zero();
        for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) exact += p.V[std::size_t(k)] * p.gradW[std::size_t(k)];
        const Real norm = g.norm(), exactNorm = exact.norm();
        const bool band = norm * p.h[ii] > reliableNormal_;
        const bool thin = !band && freeSurface[ii] && exactNorm * p.h[ii] > reliableNormal_;
        w.gradient[ii] = exact;
        w.reliable[ii] = band || thin ? 1 : 0;
        w.unitNormal[ii] = band ? Vec<Dim>(g / norm) : thin ? Vec<Dim>(exact / exactNorm) : Vec<Dim>::Zero();
        normal[ii] = w.unitNormal[ii];
    }

    if (surfaceFit_) fitCurvature(s, p);
    else divergenceCurvature(p);

    // 6. Smoothing: Shepard averages of kappa over the reliable-normal neighbours (the kept
    //    pairs of step 4). The divergence of a unit normal is a second derivative of the particle
    //    positions, so particle-scale disorder of the surface gives kappa an error of order
    //    (disorder) / h^2, which the force turns into acceleration of that disorder; averaging over
    //    the support removes it while keeping curvatures resolved by the support (1/R).
    //    Off by default (curvatureSmoothing 0). Measured on the square droplet (cubic spline,
    //    kgf): a plain average ran the default case (dx 1/40 mm) to 15 ms instead of 5.4 ms but
    //    biased the static disc's kappa by +3.4%; with kappa_j moved to x_i as below the disc is
    //    unbiased and the coarse case (dx 1/20 mm) runs 10 ms (kinetic energy 5% of its peak),
    //    but the default case stops at 3.8 ms. Neither is a fix; kept as an option to study.
    for (int pass = 0; pass < smoothing_; ++pass) {
        w.smoothed.assign(n, 0.0);
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
        for (Index i = 0; i < ni; ++i) {
            const std::size_t ii = std::size_t(i);
            if (!w.reliable[ii]) continue;
            Real sum = 0.0, sumW = 0.0;
            for (Index k = list.offsets[ii]; k < list.offsets[ii + 1]; ++k) {
                const std::size_t kk = std::size_t(k);
                if (!w.keep[kk]) continue;
                // kappa_j moved along the normal to x_i (the parallel-curve relation of step 5):
                // the reliable neighbours lie on the inner side, where a convex surface's level
                // sets are more curved, and a plain average would bias kappa up (+3.4% on a
                // static disc at R = 11 dx).
                const Real kj = w.kappa[std::size_t(list.neighbours[kk])];
                const Real wv = p.W[kk] * p.V[kk];
                sum += wv * parallelCurvature<Dim>(kj, w.unitNormal[ii].dot(p.dx[kk]));
                sumW += wv;
            }
            w.smoothed[ii] = sumW > 0 ? sum / sumW : w.kappa[ii];
        }
        std::swap(w.kappa, w.smoothed);
    }

    // 7. The force sigma kappa n^ delta with the surface delta of the smoothed colour.
    const Real scale = sigma() / (1.0 - surfaceColour);
    w.force.resize(n);
    w.delta.resize(n);
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        const Real kappa = w.kappa[ii];
        const Real delta = w.reliable[ii] ? std::max(w.unitNormal[ii].dot(w.gradient[ii]), Real(0)) : Real(0);
        w.delta[ii] = delta;
        w.force[ii] = (scale * kappa * delta * f.mass[ii] / f.density[ii]) * w.unitNormal[ii]; // m a
        curvature[ii] = kappa;
        fallback[ii] = !w.reliable[ii] ? 0 : surfaceFit_ ? (w.fitted[ii] ? 0 : 1) : w.restricted.level[ii];
    }

    // 8. No net force. The surface integral of sigma kappa n over a closed surface vanishes; the
    //    particle sum does not (curvature noise), and on the square droplet the residual drove
    //    the drop at 0.04 m/s after 30 ms, a tenth of the capillary velocity, with a kinetic
    //    energy that never decays. The residual goes back to the band in proportion to the
    //    surface delta, where the force acts (zeroNetForce, default on).
    Vec<Dim> net = Vec<Dim>::Zero();
    Real deltaVolume = 0.0;
    if (zeroNetForce_) {
        for (std::size_t i = 0; i < n; ++i) {
            net += w.force[i];
            deltaVolume += w.delta[i] * f.mass[i] / f.density[i];
        }
    }
    const Vec<Dim> perDelta = deltaVolume > 0 ? Vec<Dim>(net / deltaVolume) : Vec<Dim>::Zero();
#pragma omp parallel for schedule(static) if (ni >= parallelThreshold)
    for (Index i = 0; i < ni; ++i) {
        const std::size_t ii = std::size_t(i);
        if (!w.reliable[ii]) continue;
        acceleration[ii] += (w.force[ii] - w.delta[ii] * f.mass[ii] / f.density[ii] * perDelta) / f.mass[ii];
    }
}

template void Csf::accelerate<1>(FluidSystem<1>&, const PairData<1>&, std::vector<Vec<1>>&);
template void Csf::accelerate<2>(FluidSystem<2>&, const PairData<2>&, std::vector<Vec<2>>&);
template void Csf::accelerate<3>(FluidSystem<3>&, const PairData<3>&, std::vector<Vec<3>>&);

} // namespace sph

namespace {
const sph::Register<sph::SurfaceTension, sph::Csf> reg{
    "csf", "Continuum surface force, corrected normals and curvature (Brackbill 1992, Morris 2000)"};
} // namespace
