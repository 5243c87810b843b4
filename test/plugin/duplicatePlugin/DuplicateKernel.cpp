// Test plugin that registers a key libsph already has ("cubicSpline"): loading it must be an
// error naming both origins, never a silent replacement.
#include "sph/kernels/Kernel.hpp"

namespace {

struct BoxShape {
    static constexpr sph::Real support = 1.0;
    static sph::Real alpha(int dim) { return dim == 1 ? 0.5 : dim == 2 ? 1.0 / 3.14159265358979323846 : 0.75 / 3.14159265358979323846; }
    static sph::Real w(sph::Real, int) { return 1.0; }
    static sph::Real dwdq(sph::Real, int) { return 0.0; }
};

const sph::Register<sph::Kernel, sph::KernelOf<BoxShape>> reg{"cubicSpline", "a second cubicSpline (test)"};

} // namespace
