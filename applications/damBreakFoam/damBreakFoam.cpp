// damBreakFoam: weakly compressible SPH for free-surface flows with walls and gravity (the
// paper's 2D dam break). Reads the case written by generateParticles (0/fluid.vtp, 0/wall.vtp)
// and system/{controlDict,sphSchemes,sphSolution}, constant/{physicalProperties,g}.
// The solver core is libsph's WcsphSolver; this is the application around it.
#include "sph/case/Application.hpp"
#include "sph/physics/FlowRun.hpp"

int main(int argc, char** argv)
{
    sph::Arguments args("damBreakFoam", "weakly compressible SPH free-surface solver (walls, gravity)");
    return sph::runApplication(args, argc, argv, [](sph::Case& c, const sph::Arguments&) {
        switch (sph::caseDimensionOf(c)) {
        case 2: sph::runFlow<2>(c, "damBreakFoam"); break;
        case 3: sph::runFlow<3>(c, "damBreakFoam"); break;
        default: sph::runFlow<1>(c, "damBreakFoam"); break;
        }
        return 0;
    });
}
