// wcsphFoam: the general weakly compressible SPH solver for single-phase flows. Walls, gravity
// and periodic axes are all optional (system/particleDict, constant/g), so it runs closed,
// open-channel and fully periodic cases such as the Taylor-Green vortex. damBreakFoam and
// dropletSolver are its specialisations for free surfaces under gravity and for a free droplet
// with surface tension; all three share libsph's WcsphSolver and time loop (runFlow).
#include "sph/case/Application.hpp"
#include "sph/physics/FlowRun.hpp"

int main(int argc, char** argv)
{
    sph::Arguments args("wcsphFoam", "weakly compressible SPH for single-phase flows (walls, gravity, periodic axes)");
    return sph::runApplication(args, argc, argv, [](sph::Case& c, const sph::Arguments&) {
        switch (sph::caseDimensionOf(c)) {
        case 2: sph::runFlow<2>(c, "wcsphFoam"); break;
        case 3: sph::runFlow<3>(c, "wcsphFoam"); break;
        default: sph::runFlow<1>(c, "wcsphFoam"); break;
        }
        return 0;
    });
}
