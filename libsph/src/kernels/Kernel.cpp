// Kernel base class: the kernel registry (one instance per process, created on first use), run-time
// selection from `kernel { type <name>; hOverDx <ratio>; }` and the keyword every kernel reads.
// Keywords: type (selection), hOverDx (smoothing length / particle spacing, default 1.3, > 0).
#include "sph/kernels/Kernel.hpp"

#include <sstream>
#include <string>

namespace sph {

namespace {

void checkDim(const Dictionary& dict, int dim)
{
    if (dim < 1 || dim > 3) {
        dict.error("", "Kernel dimension must be 1, 2 or 3 (got " + std::to_string(dim) + ")");
    }
}

} // namespace

Kernel::Registry& Kernel::registry()
{
    static Registry r{"kernels", "kernel"};
    return r;
}

std::unique_ptr<Kernel> Kernel::New(const Dictionary& dict, int dim)
{
    // Checked before selection so a bad dimension is reported as such, not as a kernel problem.
    checkDim(dict, dim);
    return registry().select(dict, dict, dim);
}

Kernel::Kernel(const Dictionary& dict, int dim)
    : dim_(dim), hOverDx_(dict.getOrDefault<Real>("hOverDx", 1.3))
{
    // Kernels may also be built directly (KernelOf<Shape>), so the constructor checks too; the
    // shapes' alpha(dim) rely on it.
    checkDim(dict, dim);
    if (!(hOverDx_ > 0.0)) { // also rejects NaN
        std::ostringstream msg;
        msg << "hOverDx " << hOverDx_
            << " must be positive: it is the smoothing length in units of the particle spacing"
               " (typically 1.2 to 1.5)";
        dict.error("hOverDx", msg.str());
    }
}

} // namespace sph
