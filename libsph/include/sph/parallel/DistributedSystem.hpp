#pragma once
// The particles of one process in a -parallel run (issue #16), for a solver that does not know
// about processes: the fluid and wall particles this process owns and, before each step, copies
// of the other processes' particles within `width` of its own (the halo), which the solver then
// steps as if they were its own.
//
// Why that is exact: an owned particle's rates read its neighbours' values and the neighbours'
// own per-particle results (a correction's operators in the reverse form, delta-SPH's density
// gradients, the walls' extrapolated pressures), which read the neighbours' neighbours; and the
// continuity pass reads a neighbour's new velocity, whose acceleration read those results
// around it: three layers. With width >= three kernel radii plus the step's drift, every such
// neighbourhood is complete on this process, so the owned particles get the one-process rates
// (summation order aside: test/mpi/testMpiDistributedStep.cpp, 1e-14 of max |v| after 100
// steps on 2 and 3 processes; with two radii, 6e-9). The halo's
// own rates are not complete: the halo is dropped after the step and copied afresh, with the
// owners' new values, before the next. The price is the halo's rates computed for nothing and a
// neighbour search every step; overlapping the exchange with the interior comes later.
//
// Each particle carries its owner in the integer field `owner` (written with the output, as
// OpenFOAM's decomposePar -cellDist). The fluid is re-decomposed before every step (with the walls
// too, so that each subdomain's walls are those next to its fluid), and particles that moved
// migrate to their new subdomain. Not yet: particle shifting and surface tension (a global
// maximum speed, more layers of neighbours), periodic images, and re-decomposing only when the
// load is out of balance (today: before every step).
#include "sph/core/Export.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/Decomposition.hpp"
#include "sph/physics/FluidSystem.hpp"

#include <cstddef>

namespace sph {

template <int Dim>
class SPH_EXPORT DistributedSystem {
public:
    // `system` holds, on each process, its share of the particles (any share: all of them on
    // the master, say, or none); they are decomposed and migrated here (collective).
    DistributedSystem(FluidSystem<Dim>& system, Real width, DecompositionSettings::Method method,
                      const Communicator& comm = Communicator::world());

    // Before a step (collective): drops the halo, re-decomposes the fluid and walls, migrates
    // them and copies in the fresh halo of both sets.
    void beforeStep();
    // Drops the halo (after the last step, before output or comparison).
    void dropHalo();

    // The particles owned here, counted in the system's current sets.
    std::size_t ownedFluid() const;
    std::size_t ownedWall() const;
    // max |v|^2 and |a|^2 over every process's owned fluid (collective): for the solver's
    // stableStep(vmax2, amax2).
    void maxima(Real& vmax2, Real& amax2) const;

    // Every process's owned particles on the master, ordered by id (collective; an empty
    // system elsewhere): what the function objects and the output read.
    FluidSystem<Dim> gathered() const;

    const Communicator& communicator() const { return comm_; }

private:
    // Decomposes the owned fluid and walls together and migrates them; every particle here is
    // then owned here (field `owner`).
    void redistribute();
    void addHalo();

    FluidSystem<Dim>& s_;
    Real width_;
    DecompositionSettings::Method method_;
    const Communicator& comm_;
};

extern template class DistributedSystem<1>;
extern template class DistributedSystem<2>;
extern template class DistributedSystem<3>;

} // namespace sph
