#pragma once
// The time loop shared by the flow solvers (damBreakFoam, dropletSolver): start or restart from a
// time directory, step with the WCSPH core, write time directories and the .pvd series, run the
// function objects, log progress, and stop cleanly when a stability guard trips.
//
// Stability guards (system/sphSolution guards { ... }): a non-finite position, velocity or
// density, a particle outside `domain`, a density outside `density (min max)` times rho0 (for
// particles with at least `splashNeighbours` (6) neighbours: the bulk and the free surface, not
// droplets of a few particles), or a
// time step below `minDeltaT` stops the run with a message naming the time, the particle and the
// quantity; the last good state (before the failing step) is written to its time directory first.
#include "sph/case/Case.hpp"
#include "sph/core/Export.hpp"
#include "sph/physics/FluidSystem.hpp"
#include "sph/physics/SurfaceForce.hpp"

#include <functional>
#include <memory>
#include <string>

namespace sph {

struct RunSummary {
    Index steps = 0;
    Real wallSeconds = 0.0;
    Real particleSteps = 0.0;      // (fluid + wall particles) x steps
    Real interactions = 0.0;       // fluid-target pairs summed over the steps
};

// Builds the surface force of a case (dropletSolver), or returns null.
template <int Dim>
using SurfaceForceFactory = std::function<std::unique_ptr<SurfaceForce<Dim>>(Case&, FluidSystem<Dim>&)>;

// Runs the case to endTime (system/controlDict). `requireWalls` / `allowGravity` let an
// application state what its scene has (the droplet has neither), checked against the case.
template <int Dim>
SPH_EXPORT RunSummary runFlow(Case& c, const std::string& application,
                              const SurfaceForceFactory<Dim>& surfaceForce = {});

// The space dimension of a case: system/particleDict `dimension` (default 2).
SPH_EXPORT int caseDimensionOf(Case& c);

} // namespace sph
