// Registers the quintic B-spline M6 kernel as `quinticSpline` (Morris 1996). Reads hOverDx.
#include "QuinticSpline.hpp"

namespace {
const sph::Register<sph::Kernel, sph::QuinticSpline> reg{
    "quinticSpline", "Quintic B-spline M6, support 3h (Morris 1996)"};
} // namespace
