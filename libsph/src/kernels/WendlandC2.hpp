#pragma once
// Wendland C2 kernel (Wendland 1995, Adv. Comput. Math. 4:389; as used in SPH by Dehnen & Aly
// 2012, MNRAS 425:1068), support 2h. 2D/3D: w = (1 - q/2)^4 (2q + 1), alpha = 7/(4 pi),
// 21/(16 pi). 1D uses Wendland's 1D function, w = (1 - q/2)^3 (3q/2 + 1), alpha = 5/8
// (methods.md §1). Keywords: hOverDx (Kernel).
#include "sph/kernels/Kernel.hpp"

namespace sph {

struct WendlandC2Shape {
    static constexpr Real support = 2.0;

    static Real alpha(int dim)
    {
        return dim == 1 ? 5.0 / 8.0
             : dim == 2 ? 7.0 / (4.0 * Kernel::pi)
                        : 21.0 / (16.0 * Kernel::pi);
    }
    static Real w(Real q, int dim)
    {
        const Real a = 1.0 - 0.5 * q;
        const Real a3 = a * a * a;
        if (dim == 1) return a3 * (1.5 * q + 1.0);
        return a3 * a * (2.0 * q + 1.0);
    }
    static Real dwdq(Real q, int dim)
    {
        const Real a = 1.0 - 0.5 * q;
        if (dim == 1) return -3.0 * q * a * a;
        return -5.0 * q * a * a * a;
    }
};

using WendlandC2 = KernelOf<WendlandC2Shape>;

} // namespace sph
