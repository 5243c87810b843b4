// Registers the Wendland C4 kernel as `wendlandC4` (Wendland 1995; 1D form in 1D). Reads hOverDx.
#include "WendlandC4.hpp"

namespace {
const sph::Register<sph::Kernel, sph::WendlandC4> reg{
    "wendlandC4", "Wendland C4, support 2h, 1D form in 1D (Wendland 1995)"};
} // namespace
