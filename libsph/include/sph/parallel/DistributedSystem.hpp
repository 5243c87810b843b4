#pragma once
// The particles of one process in a -parallel run (issue #16): the fluid and wall particles this
// process owns and copies of the other processes' particles within `width` of its own (the
// halo), with width = one kernel radius plus the step's drift. The solver (WcsphSolver::setHalo,
// through SolverHalo) computes rates for the owned particles alone and reads the halo as sources.
// What a pair reads of a neighbour beyond its state (the walls' extrapolated pressures, a
// correction's operators in the conservative forms, the new velocities, delta-SPH's density
// gradients) needs the neighbour's own neighbours, which may not be here: the solver gets those
// results from their owners between its passes (fillFluid, fillWall), three message rounds a
// step, plus the refresh of the halo's state before it. The owned particles then get the
// one-process rates (summation order aside: test/mpi/testMpiDistributedStep.cpp, 100 steps on 2
// and 3 processes).
//
// Each particle carries its owner in the integer field `owner` (written with the output, as
// OpenFOAM's decomposePar -cellDist). With a halo skin of 0, the fluid is re-decomposed before
// every step (with the walls too, so that each subdomain's walls are those next to its fluid),
// particles that moved migrate to their new subdomain and the halo is built afresh. With a skin
// s > 0 the halo is built s wider and kept, as a Verlet list is, until some fluid particle has
// moved s / 2 since: until then no pair can have come within the width that was not within
// width + s, and each step only refreshes the halo's state from its owners (one message round,
// no decomposition, migration or search). The order of the particles is then this class's
// (owned ones sorted by cell, then the halo by source process): the solver keeps it. Each
// rebuild re-decomposes the particles weighted by their cost: a fluid particle 4 wall
// particles, times a factor (field `cost`) that the measured work of their process corrects once
// the imbalance exceeds maxImbalance (addWork). Not yet: particle shifting and surface tension (a
// global maximum speed, the surface's own passes), periodic images.
#include "sph/core/Export.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/Decomposition.hpp"
#include "sph/parallel/Halo.hpp"
#include "sph/physics/FluidSystem.hpp"
#include "sph/physics/SolverHalo.hpp"

#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace sph {

template <int Dim>
class SPH_EXPORT DistributedSystem final : public SolverHalo {
public:
    // `system` holds, on each process, its share of the particles (any share: all of them on
    // the master, say, or none); they are decomposed and migrated here (collective).
    // haloSkin: see above (0: rebuild before every step); sortCell > 0: the owned particles are
    // sorted by cells of that size at every rebuild (memory locality for the pair loops).
    // maxImbalance: see addWork.
    DistributedSystem(FluidSystem<Dim>& system, Real width, DecompositionSettings::Method method,
                      const Communicator& comm = Communicator::world(), Real haloSkin = 0.0, Real sortCell = 0.0,
                      Real maxImbalance = 1.2);

    // The seconds this process spent stepping its particles (the caller's measurement). At each
    // re-decomposition, if the busiest process worked more than maxImbalance times the mean
    // since the last, the particles are weighted by what their process's work cost (load
    // balancing by measured time).
    void addWork(double seconds) { work_ += seconds; }
    // max/mean of the work measured before the last re-decomposition (0 before any), and how
    // often it exceeded maxImbalance.
    Real imbalance() const { return imbalance_; }
    std::size_t rebalances() const { return rebalances_; }

    // Before a step (collective): either drops the halo, re-decomposes the fluid and walls,
    // migrates them and copies in a fresh halo of both sets (every field), and returns true (the
    // particles have changed: the solver must search afresh); or refreshes the halo's state and
    // returns false.
    bool beforeStep();
    // One line a process, for the log: its owned fluid and wall particles and its halo
    // (collective; the master's answer holds every process).
    std::string summary() const;
    // Halo rebuilds so far (the construction's included).
    std::size_t rebuilds() const { return rebuilds_; }
    // Drops the halo (after the last step, before output or comparison).
    void dropHalo();

    // The particles owned here: the first of the system's current sets (SolverHalo).
    std::size_t ownedFluid() const override { return fluidHalo_.owned(); }
    std::size_t ownedWall() const override { return wallHalo_.owned(); }
    // The halo's entries of solver arrays from their owners (SolverHalo; one message round).
    void fillFluid(const std::vector<Array>& arrays) const override { fill(fluidHalo_, arrays); }
    void fillWall(const std::vector<Array>& arrays) const override { fill(wallHalo_, arrays); }
    // max |v|^2 and |a|^2 over every process's owned fluid (collective): for the solver's
    // stableStep(vmax2, amax2).
    void maxima(Real& vmax2, Real& amax2) const;

    // This process's owned particles (not collective): its piece of the output.
    FluidSystem<Dim> owned() const;
    // Every process's owned particles on the master, ordered by id (collective; an empty
    // system elsewhere): what the function objects and the output read.
    FluidSystem<Dim> gathered() const;
    // The fields that gatheredSelected() gathers: the master's names (collective, once; the
    // names passed elsewhere are ignored).
    void selectGatheredFields(const std::vector<std::string>& fields);
    // The same as gathered() with the selected fields alone (of both sets; the others are empty
    // on the master) and in the processes' order, not sorted: what the function objects read
    // after a step, at a fraction of the cost.
    FluidSystem<Dim> gatheredSelected() const;

    const Communicator& communicator() const { return comm_; }

private:
    // Decomposes the owned fluid and walls together and migrates them; every particle here is
    // then owned here (field `owner`).
    void redistribute();
    // The weights' cost factor from the measured work (collective; see addWork).
    void balance();
    void addHalo();
    // The halo's state from its owners (the halo of the last addHalo, its layout unchanged): the
    // fluid's positions, velocities, densities and density rates, what a step reads of it before
    // the solver fills the rest (the walls are fixed).
    void refreshHalo();
    void fill(const HaloExchange<Dim>& halo, const std::vector<Array>& arrays) const;
    // Whether some process's fluid has moved haloSkin / 2 since the last rebuild (collective).
    bool movedTooFar() const;

    FluidSystem<Dim>& s_;
    Real width_;
    DecompositionSettings::Method method_;
    const Communicator& comm_;
    Real haloSkin_, sortCell_;
    HaloExchange<Dim> fluidHalo_, wallHalo_;
    std::vector<Vec<Dim>> xBuilt_; // the owned fluid's positions at the last rebuild
    std::size_t rebuilds_ = 0;
    std::set<std::string> selected_; // selectGatheredFields
    Real maxImbalance_;
    double work_ = 0.0;         // seconds of work since the last decomposition
    Real imbalance_ = 0.0;
    std::size_t rebalances_ = 0;
};

extern template class DistributedSystem<1>;
extern template class DistributedSystem<2>;
extern template class DistributedSystem<3>;

} // namespace sph
