// Registers the Wendland C2 kernel as `wendlandC2` (Wendland 1995; 1D form in 1D). Reads hOverDx.
#include "WendlandC2.hpp"

namespace {
const sph::Register<sph::Kernel, sph::WendlandC2> reg{
    "wendlandC2", "Wendland C2, support 2h, 1D form in 1D (Wendland 1995)"};
} // namespace
