#pragma once
// `csf`: continuum surface force (Brackbill, Kothe & Zemach 1992) as in Morris (2000), with the
// normals and the curvature computed by the case's correction (methods.md §4,
// methods-reference.md §1.9 and §3.6; the paper uses kgf). Per step, on the fluid particles:
//
//   1. smoothed colour  c~_i = sum_j V_j W_ij (c = 1 on every fluid particle; the same sum as the
//      solver's field `kernelSum`). Free surface (field `freeSurface`): c~_i < freeSurface
//      (default 0.9). With the cubic spline at h = 1.3 dx, c~ is 0.76 on the outer layer of a
//      plane or gently curved surface (1/2 at the surface plus the kernel mass within dx/2 of it)
//      and 0.99 one spacing in, so the criterion flags the outer layer and nothing else.
//   2. normal           n_i = sum_j b_ij (c~_j - c~_i), the correction's gradient over i's whole
//      neighbourhood (b_ij = V_j grad_i W_ij for `none`: Morris eq. 17). It points into the drop.
//      On a disc of particles the kgf/fpm normal is within 0.003 rad of the radius, plain SPH's
//      within 0.01 and the gradient of the kernel sum (below) within 0.2.
//   3. reliable normal  N_i = 1 if |n_i| h > reliableNormal (default 0.05), else 0; unit normal
//      n^_i = n_i / |n_i| (field `normal`, 0 where N_i = 0). The threshold leaves out the bulk,
//      where n is the noise of a nearly constant c~; it keeps the two outer layers. Where the
//      drop is thinner than the support (a jet), c~ is uniform across it and n vanishes: on
//      free-surface particles the exact gradient of c~(x) (step 5) then gives N_i and n^_i.
//   4. curvature        kappa_i = -sum_j b'_ij . (n^_j - n^_i), with the weights b' of the same
//      correction computed on the restricted neighbourhood N_j = 1 (a masked computation: the
//      bulk's unreliable normals must not enter the divergence); where that thin neighbourhood is
//      degenerate the correction falls back per particle (field `curvatureFallback`). kappa > 0
//      for a convex drop (field `curvature`, 0 where N_i = 0).
//      Centroid shift (corrections that fit the field, i.e. not `none`): a linear fit over the
//      one-sided restricted neighbourhood returns the divergence at the neighbourhood's centroid
//      x_i + s n^_i (s = n^ . sum W V d / sum W V over the kept pairs), not at x_i; on the
//      surface particles s ~ 0.3 dx inwards, which biased kappa by +1.3% at R = 22 dx (first
//      order in dx). The level sets of the normal field are parallel curves, whose curvature
//      moves along the normal as kappa(x_i) = kappa / (1 + kappa s / (d - 1)) (d = dimension):
//      applied, it takes the mean curvature of a static disc from +1.3% to -0.1% (kgf).
//   5. acceleration     a_i += sigma kappa_i n^_i delta_i / rho_i (N_i = 1 only), with the surface
//      delta delta_i = n^_i . grad c~(x_i) / (1 - c~_s), grad c~(x_i) = sum_j V_j grad_i W_ij the
//      exact gradient of the smoothed colour field c~(x) = sum_j V_j W(x - x_j).
//
// The normalisation 1 / (1 - c~_s), c~_s = 1/2. CSF replaces the jump condition p_in - p_out =
// sigma kappa by a volume force sigma kappa grad(c) whose integral across the interface is
// sigma kappa because c jumps by 1. Here the drop is single-phase: there are no outside
// particles, and the smoothed colour only falls from 1 in the bulk to c~_s = 1/2 at the surface
// (for a symmetric kernel half the support is empty there): |grad c~| integrates to 1/2 across
// the particle band, and a plain sigma kappa grad(c~) gives half the Laplace pressure (in a
// two-phase CSF the other half acts on the outer fluid's particles). Dividing by 1 - c~_s makes
// the delta integrate to 1. The delta uses the exact gradient of c~(x), not the corrected one:
// the particles at (k + 1/2) dx from the surface sample grad c~ at the midpoints of the band,
// and the midpoint rule integrates its bell-shaped profile (even about the surface) to within
// 3% at h = 1.3 dx; a corrected gradient fitted to the sampled c~ on the one-sided support
// misses the steep part outside the outer layer and integrates to 0.33 instead of 1/2. On a
// curved surface kappa_i = 1/r_i (not 1/R) in the band, and the particles' area weighting r_i/R
// cancels it, so sum_i m_i a_i over half a drop is the 2 sigma of Young-Laplace (unit test
// ForceOnHalfTheDiscIsTwoSigma; the droplet tutorial measures the Laplace pressure).
//
// `curvature surfaceFit` replaces steps 4 and 5 on the free-surface particles by the curvature
// of a quadric fitted to the positions of the surface particles around each (in the frame of its
// normal from step 2), moved half a spacing outwards to the surface; the band below takes the
// mean of its surface neighbours' (SurfaceFitCurvature.hpp says why: the divergence of colour
// normals reads a particle pushed out of the surface as a dent, and its force drives it further
// out; the square droplet blew up within 2-7 ms with it, and relaxes to a circle with the fit).
//
// After step 5 the net force is removed (zeroNetForce): sum_i m_i a_i over a closed surface is
// zero in the continuum but not on the particles, and the residual drives the whole drop.
//
// Keywords: type csf; sigma (N/m, > 0); curvature (divergence | surfaceFit; default divergence,
// the paper's method); reliableNormal (0.05, > 0); freeSurface (0.9, in (0, 1)); maxCurvature
// (0.5: |kappa| h is clipped to it, > 0); curvatureSmoothing (0: passes of a Shepard average of
// kappa over the reliable-normal neighbours, >= 0; see the .cpp for measurements); zeroNetForce
// (yes).
#include "sph/corrections/Correction.hpp"
#include "sph/physics/SurfaceTension.hpp"

#include <tuple>

namespace sph {

class Csf : public SurfaceTensionOf<Csf> {
public:
    Csf(const Dictionary& dict, const Dictionary& correction);

    // The continuum smoothed colour at a plane free surface (see above).
    static constexpr Real surfaceColour = 0.5;

    template <int Dim>
    void accelerate(FluidSystem<Dim>& s, const PairData<Dim>& p, std::vector<Vec<Dim>>& acceleration);

private:
    template <int Dim>
    void fitCurvature(FluidSystem<Dim>& s, const PairData<Dim>& p);
    template <int Dim>
    void divergenceCurvature(const PairData<Dim>& p);

    template <int Dim>
    struct Work {
        std::vector<Real> colour, kappa, smoothed, delta;
        std::vector<Vec<Dim>> gradient, colourGradient, unitNormal, force;
        std::vector<std::uint8_t> reliable, fitted;
        PairMask keep;
        Weights<Dim> full, restricted;
        GradientOperators<Dim> ops;
    };

    std::unique_ptr<Correction> correction_;
    Real reliableNormal_;
    Real freeSurface_;
    bool centroidShift_;
    Real maxCurvature_;
    int smoothing_;
    bool zeroNetForce_;
    bool surfaceFit_;
    std::tuple<Work<1>, Work<2>, Work<3>> work_;
};

} // namespace sph
