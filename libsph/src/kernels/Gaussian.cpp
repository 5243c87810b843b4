// Registers the Gaussian kernel cut at 3h and renormalised as `gaussian` (Gingold & Monaghan 1977).
// Reads hOverDx.
#include "Gaussian.hpp"

namespace {
const sph::Register<sph::Kernel, sph::Gaussian> reg{
    "gaussian", "Gaussian exp(-q^2) cut at 3h, renormalised (Gingold & Monaghan 1977)"};
} // namespace
