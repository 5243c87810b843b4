#pragma once
// The function objects of a flow run (system/controlDict `functions`), run after each step.
//
// One process: each model reads the whole system. A -parallel run has two paths:
// - a model whose row is made of sums and maxima (FunctionObject::reduces, with a reach within
//   the kernel radius) is built on every process; each computes the parts of its own particles
//   (the halo's positions refreshed first when a part reads its neighbours), and one sum and one
//   max over the processes, for every such model due at the step together, give the master the
//   totals for its row;
// - the others run on the master, on the fields they read gathered there, at the steps at which
//   one of them is due.
// With the dam break's surgeFront, columnHeight and energy due at every step and the probes every
// tenth, the particles are gathered every tenth step instead of every step.
#include "sph/case/Case.hpp"
#include "sph/functionObjects/FunctionObject.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/DistributedSystem.hpp"
#include "sph/physics/FluidSystem.hpp"

#include <memory>
#include <vector>

namespace sph {

template <int Dim>
class RunFunctions {
public:
    // Builds the models of the case (collective in a parallel run: `distributed` not null).
    // `radius` is the kernel radius, within which the halo holds every neighbour.
    RunFunctions(Case& c, FunctionObjectContext context, FluidSystem<Dim>& s,
                 DistributedSystem<Dim>* distributed, Real radius, const Communicator& comm);

    // Runs the models due at the system's step and time (collective in a parallel run).
    void execute();
    // Puts every row written so far into the files.
    void flush();

private:
    void executeReducing();
    void executeGathered();

    FluidSystem<Dim>& s_;
    DistributedSystem<Dim>* distributed_;
    const Communicator& comm_;
    std::vector<std::unique_ptr<FunctionObject>> reducing_; // on every process (parallel runs)
    std::vector<std::unique_ptr<FunctionObject>> gathered_; // on the master alone
    bool readsNeighbours_ = false; // a reducing model's parts read the halo
    bool readsEvery_ = false;      // a gathered model reads every field
    FluidSystem<Dim> all_;         // what the gathered models read
};

} // namespace sph
