#pragma once
// ridgeFpm: the finite particle method with Tikhonov (ridge) regularisation, written as a user's
// plugin to show how a correction is added to libsph without touching it.
//
// What. FPM (M.B. Liu, W.P. Xie & G.R. Liu, Appl. Math. Model. 29 (2005) 1252-1270; libsph's
// `fpm`, methods-reference.md §1.4) solves, per particle i, the (Dim+1)^2 system
//     A y = sum_j psi_j f_j,   y = (f_i, h grad f_i),
//     psi_j = (W_ij V_j, h grad_i W_ij V_j),   A = sum_j psi_j (1, d_ij / h)^T,
// non-dimensionalised with h = h_i so that every entry is O(1). Where A is nearly singular
// (splashes, a free surface, collinear neighbours) the plain solve amplifies noise without bound,
// and `fpm` then falls back to CSPM as a whole. ridgeFpm instead solves the Tikhonov-regularised
// normal equations (methods-reference.md §1.8; A.N. Tikhonov, Soviet Math. Dokl. 4 (1963) 1035;
// ridge regression: A.E. Hoerl & R.W. Kennard, Technometrics 12 (1970) 55-67; the same form
// (B^T B + eps I)^-1 B^T is SPHinXsys' weighted kernel gradient correction, Ren et al., CMAME
// 2023, doi 10.1016/j.cma.2023.116460)
//     N y0 = A^T b,   N = A^T A + lambda I,
// so the operator is bounded (|N^-1 A^T|_2 <= 1 / (2 sqrt(lambda))) and directions the
// neighbours do not determine get a zero gradient instead of a huge one: an isolated particle
// keeps its own value, a particle with collinear neighbours gets the derivative along their line
// right.
//
// Refinement. Ridge biases even a regular system: y0 = y - lambda N^-1 y, a relative error
// lambda / sigma^2 per singular value sigma of A, i.e. about 1e-10 for lambda = 1e-10, which is
// already above round-off for a linear field. `refinements` steps of iterated Tikhonov
// regularisation (Engl, Hanke & Neubauer, Regularization of Inverse Problems, Kluwer 1996; M.
// Hanke & C.W. Groetsch, J. Optim. Theory Appl. 98 (1998) 37-53), each re-solving the same system
// for the residual, y_{m+1} = y_m + N^-1 A^T (b - A y_m), cut that bias to
// (lambda / (sigma^2 + lambda))^(m+1): linear fields are reproduced to round-off wherever
// sigma^2 >> lambda, while directions with sigma^2 << lambda stay damped (filter factor about
// (m+1) sigma^2 / lambda; the operator bound becomes (m+1) / (2 sqrt(lambda))). refinements 0 is
// plain ridge.
//
// Weights. Everything is linear in b, so the per-particle operator C (y = C sum_j psi_j f_j) is
// formed once and (a_ij, h b_ij) = C psi_j, as for every libsph correction (methods.md §2).
//
// Diagnostics and fallback, per particle (Weights::level, written as fallbackLevel):
//   0  ridgeFpm, first-order consistent: the reproduction defect |C A - I|_1 of the
//      non-dimensional system (the relative error of a linear field's (f_i, h grad f_i)) is at
//      most `consistencyTolerance`;
//   1  ridgeFpm, regularised: the defect is larger (a nearly degenerate neighbourhood); the
//      weights are still bounded, but not exact for linear fields in the damped directions;
//   2  CSPM (Chen & Beraun 1999, diagonal normalisation, Shepard values), if N itself is
//      numerically singular (1-norm reciprocal condition number below 1e-12, which needs lambda
//      of about 1e-12 or less, e.g. lambda 0 on a singular A) or not finite;
//   3  none (traditional SPH) if CSPM's diagonal is degenerate too (fewer than Dim + 1
//      neighbours or a diagonal condition number above 1e4, as libsph's `cspm`).
// The discontinuity cut works as for libsph's own models (computeWeights takes a pair subset):
// `correction { type discontinuityAware; correction ridgeFpm; discontinuity {...}; }`.
//
// Keywords: type ridgeFpm; lambda (default 1e-10, >= 0: the ridge parameter for the O(1)
// non-dimensional matrix); refinements (default 1, 0 ... 10); consistencyTolerance (default
// 1e-8, > 0: the largest defect reported as level 0).
#include <sph/corrections/Correction.hpp>

namespace my {

class RidgeFpm : public sph::CorrectionOf<RidgeFpm> {
public:
    explicit RidgeFpm(const sph::Dictionary& dict);

    // Called by CorrectionOf for 1D, 2D and 3D; `pairs(k)` says whether pair k enters the sums.
    template <int Dim, class Pairs>
    void computeWeights(const sph::PairData<Dim>& p, const Pairs& pairs,
                        sph::Weights<Dim>& w) const;

private:
    // Fills target i's weights and returns its level (0 or 1), or -1 writing nothing if the
    // regularised system is unusable.
    template <int Dim, class Pairs>
    int ridgeWeights(const sph::PairData<Dim>& p, std::size_t i, const Pairs& pairs,
                     sph::Weights<Dim>& w) const;

    sph::Real lambda_;
    int refinements_;
    sph::Real consistencyTolerance_;
};

} // namespace my
