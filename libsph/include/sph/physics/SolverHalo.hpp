#pragma once
// A -parallel run's halo as WcsphSolver sees it (the implementation is
// sph/parallel/DistributedSystem.hpp). Of the solver's fluid and wall particles, the first
// ownedFluid() and ownedWall() are this process's; the rest are copies of other processes'
// particles within a kernel radius (plus the skins) of them. The solver computes rates for its own
// particles alone. The copies are sources only: the per-particle results of theirs that a pair
// reads (the walls' extrapolated pressures, a correction's operators, the new velocities,
// delta-SPH's density gradients) come from their owners between the solver's passes, through
// fillFluid and fillWall.
#include "sph/core/Export.hpp"

#include <cstddef>
#include <vector>

namespace sph {

class SPH_EXPORT SolverHalo {
public:
    virtual ~SolverHalo() = default;

    virtual std::size_t ownedFluid() const = 0;
    virtual std::size_t ownedWall() const = 0;

    // An array of per-particle values of the fluid or the walls: owned + halo entries of `bytes`
    // each, the owned ones first.
    struct Array {
        void* data;
        std::size_t bytes;
    };
    // Overwrites the halo entries of every array with their owners' values: one message round
    // for all of them. Collective: every process passes the same kinds of arrays in the same
    // order. MPI is initialised for calls from the master thread alone (MPI_THREAD_FUNNELED).
    virtual void fillFluid(const std::vector<Array>& arrays) const = 0;
    virtual void fillWall(const std::vector<Array>& arrays) const = 0;
};

} // namespace sph
