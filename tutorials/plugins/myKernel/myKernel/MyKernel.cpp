// The one line that makes MyKernel selectable as `kernel { type lucy; }`.
#include "MyKernel.hpp"

namespace {
const sph::Register<sph::Kernel, my::MyKernel> reg{"lucy", "Lucy (1977) quartic, support h (myKernel plugin)"};
}
