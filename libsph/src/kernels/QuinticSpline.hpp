#pragma once
// Quintic B-spline M6 (Morris 1996, PhD thesis Monash; Morris, Fox & Zhu 1997, JCP 136:214):
// w = (3-q)^5 - 6(2-q)^5 + 15(1-q)^5, each term dropped as q passes 1 and 2, support 3h;
// alpha = 1/120, 7/(478 pi), 1/(120 pi) in 1D, 2D, 3D. The seed paper's 7/(748 pi) is a misprint
// and the often quoted 3D 3/(359 pi) is 0.28% off (methods-reference.md §2).
// Keywords: hOverDx (Kernel).
#include "sph/kernels/Kernel.hpp"

namespace sph {

struct QuinticSplineShape {
    static constexpr Real support = 3.0;

    static Real alpha(int dim)
    {
        return dim == 1 ? 1.0 / 120.0
             : dim == 2 ? 7.0 / (478.0 * Kernel::pi)
                        : 1.0 / (120.0 * Kernel::pi);
    }
    static Real w(Real q, int /*dim*/)
    {
        Real s = pow5(3.0 - q);
        if (q < 2.0) s -= 6.0 * pow5(2.0 - q);
        if (q < 1.0) s += 15.0 * pow5(1.0 - q);
        return s;
    }
    static Real dwdq(Real q, int /*dim*/)
    {
        Real s = -5.0 * pow4(3.0 - q);
        if (q < 2.0) s += 30.0 * pow4(2.0 - q);
        if (q < 1.0) s -= 75.0 * pow4(1.0 - q);
        return s;
    }

private:
    static Real pow4(Real a)
    {
        const Real a2 = a * a;
        return a2 * a2;
    }
    static Real pow5(Real a) { return pow4(a) * a; }
};

using QuinticSpline = KernelOf<QuinticSplineShape>;

} // namespace sph
