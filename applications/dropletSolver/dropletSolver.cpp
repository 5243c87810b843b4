// dropletSolver: weakly compressible SPH with surface tension for a free droplet (the paper's
// square droplet relaxing to a circle). The same solver core and time loop as damBreakFoam
// (WcsphSolver, runFlow), plus the surface-tension model of constant/physicalProperties
// `surfaceTension { type csf; sigma 0.072; }`. A free droplet has no walls and no gravity: a case
// with wall particles (0/wall.vtp) or a non-zero constant/g is an error rather than silently
// ignored, and the solver's pair loops are the ones compiled without wall and gravity terms.
#include "sph/case/Application.hpp"
#include "sph/core/Error.hpp"
#include "sph/physics/FlowRun.hpp"
#include "sph/physics/SurfaceTension.hpp"

#include <memory>
#include <string>

namespace {

template <int Dim>
void run(sph::Case& c)
{
    // Built first: a bad surfaceTension entry fails before anything is read or written.
    auto model = sph::SurfaceTension::New(c);
    sph::runFlow<Dim>(c, "dropletSolver", [&](sph::Case&, sph::FluidSystem<Dim>& s) {
        if (s.wall.size() > 0) {
            throw sph::Error("dropletSolver: the case has " + std::to_string(s.wall.size())
                             + " wall particles (wall.vtp of the start time); a free droplet has no walls"
                               " (remove `walls` from system/particleDict, or use damBreakFoam)");
        }
        if (s.gravity.squaredNorm() > 0) {
            throw sph::Error("dropletSolver: constant/g is not zero; a free droplet has no gravity"
                             " (set value to zero or remove constant/g)");
        }
        return std::make_unique<sph::SurfaceTensionForce<Dim>>(std::move(model));
    });
}

} // namespace

int main(int argc, char** argv)
{
    sph::Arguments args("dropletSolver", "weakly compressible SPH with surface tension (free droplet)");
    return sph::runApplication(args, argc, argv, [](sph::Case& c, const sph::Arguments&) {
        switch (sph::caseDimensionOf(c)) {
        case 2: run<2>(c); break;
        case 3: run<3>(c); break;
        default: run<1>(c); break;
        }
        return 0;
    });
}
