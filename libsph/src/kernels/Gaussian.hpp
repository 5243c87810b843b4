#pragma once
// Gaussian kernel (Gingold & Monaghan 1977, MNRAS 181:375), w = exp(-q^2) cut at q = 3.
// The untruncated constants 1/sqrt(pi), 1/pi, 1/pi^(3/2) lose 2.2e-5, 1.2e-4, 4.4e-4 of the mass
// to the cut, so alpha is the exact inverse of the truncated integral (methods.md §1):
//   1D  int_{-3}^{3} e^{-q^2} dq        = sqrt(pi) erf(3)
//   2D  int_0^3 2 pi q e^{-q^2} dq      = pi (1 - e^{-9})
//   3D  int_0^3 4 pi q^2 e^{-q^2} dq    = pi^(3/2) erf(3) - 6 pi e^{-9}
// W jumps by alpha e^{-9} at the cut (1.2e-4 of W(0)). Keywords: hOverDx (Kernel).
#include "sph/kernels/Kernel.hpp"

#include <cmath>

namespace sph {

struct GaussianShape {
    static constexpr Real support = 3.0;

    static Real alpha(int dim)
    {
        const Real s = support;
        const Real pi = Kernel::pi;
        const Real tail = std::exp(-s * s);
        const Real erfS = std::erf(s);
        if (dim == 1) return 1.0 / (std::sqrt(pi) * erfS);
        if (dim == 2) return 1.0 / (pi * (1.0 - tail));
        // int_0^s q^2 e^{-q^2} dq = sqrt(pi)/4 erf(s) - s/2 e^{-s^2}
        return 1.0 / (pi * std::sqrt(pi) * erfS - 2.0 * pi * s * tail);
    }
    static Real w(Real q, int /*dim*/) { return std::exp(-q * q); }
    static Real dwdq(Real q, int /*dim*/) { return -2.0 * q * std::exp(-q * q); }
};

using Gaussian = KernelOf<GaussianShape>;

} // namespace sph
