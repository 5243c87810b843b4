#pragma once
// Cubic B-spline M4 (Monaghan & Lattanzio 1985; Monaghan 1992, Annu. Rev. Astron. Astrophys. 30):
// w = 2/3 - q^2 + q^3/2 (q < 1), (2 - q)^3/6 (1 <= q < 2), support 2h; alpha = 1, 15/(7 pi),
// 3/(2 pi) in 1D, 2D, 3D (methods.md §1; the same kernel as 1 - 3/2 q^2 + 3/4 q^3 with 2/3,
// 10/(7 pi), 1/pi). Keywords: hOverDx (Kernel).
#include "sph/kernels/Kernel.hpp"

namespace sph {

struct CubicSplineShape {
    static constexpr Real support = 2.0;

    static Real alpha(int dim)
    {
        return dim == 1 ? 1.0 : dim == 2 ? 15.0 / (7.0 * Kernel::pi) : 3.0 / (2.0 * Kernel::pi);
    }
    // Both pieces, then a select: no branch to mispredict in a batched loop.
    static Real w(Real q, int /*dim*/)
    {
        const Real a = 2.0 - q;
        const Real inner = 2.0 / 3.0 - q * q + 0.5 * q * q * q, outer = a * a * a / 6.0;
        return q < 1.0 ? inner : outer;
    }
    static Real dwdq(Real q, int /*dim*/)
    {
        const Real a = 2.0 - q;
        const Real inner = q * (1.5 * q - 2.0), outer = -0.5 * a * a;
        return q < 1.0 ? inner : outer;
    }
};

using CubicSpline = KernelOf<CubicSplineShape>;

} // namespace sph
