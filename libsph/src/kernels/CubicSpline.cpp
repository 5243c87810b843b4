// Registers the cubic B-spline M4 kernel as `cubicSpline` (Monaghan 1992). Reads hOverDx.
#include "CubicSpline.hpp"

namespace {
const sph::Register<sph::Kernel, sph::CubicSpline> reg{
    "cubicSpline", "Cubic B-spline M4, support 2h (Monaghan 1992)"};
} // namespace
