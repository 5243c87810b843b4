#pragma once
// `kgf`: kernel gradient free SPH, C. Huang, J.M. Lei, M.B. Liu & X.Y. Peng, IJNMF 78 (2015)
// 691-707 (methods.md §2, methods-reference.md §1.5). As FPM with the test functions
// psi = {W_ij, d_ij^alpha W_ij}: the moment matrix A_i = sum_j W_ij V_j (1, d_ij)(1, d_ij)^T is
// symmetric positive semi-definite (inverted in closed form, non-dimensionalised with h_i), and no
// kernel derivative is needed, so kernels without a smooth gradient are allowed. Exact values and
// gradients of linear fields on any particle distribution while A_i is regular.
// Fallback chain per particle (Weights::level 0, 1, 2), kernel-gradient free like KGF itself:
//   kgf -> CSPM-type diagonal normalisation of the KGF system (Shepard values,
//          <df/dx_alpha> = sum_j (f_j - f_i) d^alpha W V / sum_j (d^alpha)^2 W V)
//       -> none (a = W V; b = grad W V if the pair data carries grad W, else 0: without a kernel
//          derivative a degenerate neighbourhood yields no gradient).
// See LocalApproximations.hpp for the degeneracy test.
// Keywords: type, maxConditionNumber (default 1e4, > 1).
#include "sph/corrections/Correction.hpp"

namespace sph {

class Kgf : public CorrectionOf<Kgf> {
public:
    explicit Kgf(const Dictionary& dict);
    bool needsKernelGradient() const override { return false; }

    template <int Dim, class Pairs, class Out>
    void computeWeights(const PairData<Dim>& p, const Pairs& pairs, Out& w) const;

private:
    Real minRcond_;
};

} // namespace sph
