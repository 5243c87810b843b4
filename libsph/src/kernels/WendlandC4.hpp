#pragma once
// Wendland C4 kernel (Wendland 1995, Adv. Comput. Math. 4:389; Dehnen & Aly 2012, MNRAS
// 425:1068), support 2h. 2D/3D: w = (1 - q/2)^6 (35 q^2/12 + 3q + 1), alpha = 9/(4 pi),
// 495/(256 pi). 1D uses Wendland's 1D function, w = (1 - q/2)^5 (2 q^2 + 5q/2 + 1), alpha = 3/4
// (methods.md §1). Keywords: hOverDx (Kernel).
#include "sph/kernels/Kernel.hpp"

namespace sph {

struct WendlandC4Shape {
    static constexpr Real support = 2.0;

    static Real alpha(int dim)
    {
        return dim == 1 ? 3.0 / 4.0
             : dim == 2 ? 9.0 / (4.0 * Kernel::pi)
                        : 495.0 / (256.0 * Kernel::pi);
    }
    static Real w(Real q, int dim)
    {
        const Real a = 1.0 - 0.5 * q;
        const Real a2 = a * a;
        const Real a4 = a2 * a2;
        if (dim == 1) return a4 * a * ((2.0 * q + 2.5) * q + 1.0);
        return a4 * a2 * ((35.0 / 12.0 * q + 3.0) * q + 1.0);
    }
    static Real dwdq(Real q, int dim)
    {
        const Real a = 1.0 - 0.5 * q;
        const Real a2 = a * a;
        const Real a4 = a2 * a2;
        if (dim == 1) return -3.5 * q * (1.0 + 2.0 * q) * a4;
        return -14.0 / 3.0 * q * (1.0 + 2.5 * q) * a4 * a;
    }
};

using WendlandC4 = KernelOf<WendlandC4Shape>;

} // namespace sph
