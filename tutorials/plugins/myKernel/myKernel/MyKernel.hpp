#pragma once
// MyKernel: the Lucy (1977) quartic kernel, written as a user's plugin to show how a model is
// added to libsph without touching it. W(r, h) = alpha w(q) / h^dim, q = r/h, support h:
//   w(q) = (1 + 3q)(1 - q)^3,  alpha = 5/4 (1D), 5/pi (2D), 105/(16 pi) (3D).
// Lucy, L.B. (1977) Astron. J. 82:1013. Keywords: hOverDx (read by sph::Kernel).
#include <sph/kernels/Kernel.hpp>

namespace my {

struct LucyShape {
    static constexpr sph::Real support = 1.0;
    static sph::Real alpha(int dim)
    {
        constexpr sph::Real pi = 3.14159265358979323846;
        return dim == 1 ? 5.0 / 4.0 : dim == 2 ? 5.0 / pi : 105.0 / (16.0 * pi);
    }
    static sph::Real w(sph::Real q, int /*dim*/)
    {
        const sph::Real a = 1.0 - q;
        return (1.0 + 3.0 * q) * a * a * a;
    }
    static sph::Real dwdq(sph::Real q, int /*dim*/)
    {
        const sph::Real a = 1.0 - q;
        return -12.0 * q * a * a;
    }
};

// KernelOf turns a shape into a run-time selectable sph::Kernel (with a batched evaluate()).
using MyKernel = sph::KernelOf<LucyShape>;

} // namespace my
