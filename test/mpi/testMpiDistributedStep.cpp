// Runs under mpirun -np 2 and -np 3: a collapsing water column in a tank, 100 steps of the
// unchanged solver on each process's owned particles plus their one-radius halo
// (sph/parallel/DistributedSystem.hpp; the solver exchanges its per-particle results through
// it), against the same 100 steps on one process. Every owned fluid particle's position,
// velocity and density must agree to 1e-9 (relative to the field's scale: the neighbour sums run
// in another order), every particle must be owned exactly once,
// and the processes must really share the work (each owns some fluid, the halo is not empty).
// Two schemes: fpm in the pressure force and the divergence (reverse form: a neighbour's own
// operator enters the pair) with the Riemann diffusion, and plain SPH with delta-SPH (a
// neighbour's density gradient enters the diffusion); each with a new halo before every step
// (halo skin 0) and fpm also with a halo kept between rebuilds (skin 0.2 h: only the halo's fields
// refreshed from their owners in between, the solver's particle order kept).
#include "sph/case/Case.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/DistributedSystem.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

const Real dx = 0.02;
const int steps = 100;

// One case folder for all processes (the master writes it, named by the master's pid).
fs::path writeCase(const std::string& name, const std::string& schemes, const Communicator& comm)
{
    const long long pid = comm.max(Real(comm.master() ? ::getpid() : 0));
    const fs::path dir = fs::temp_directory_path() / ("sphDistributed" + name + std::to_string(pid));
    if (comm.master()) {
        fs::remove_all(dir);
        fs::create_directories(dir / "system");
        fs::create_directories(dir / "constant");
        std::ofstream(dir / "system" / "controlDict") << "endTime 1; writeInterval 1;\n";
        std::ofstream(dir / "system" / "sphSchemes") << "kernel { type cubicSpline; hOverDx 1.3; }\n" << schemes;
        std::ofstream(dir / "system" / "particleDict")
            << "dimension 2; dx " << dx << ";\n"
            << "fluid { blocks ( { min (0 0); max (0.4 0.4); } ); pressure hydrostatic; freeSurface 0.4; }\n"
            << "walls ( { type box; min (0 0); max (1.0 0.6); layers 3; open (top); } );\n";
        std::ofstream(dir / "constant" / "physicalProperties")
            << "rho0 1000; mu 0.001; equationOfState { type tait; c0 20; gamma 7; }\n";
    }
    comm.barrier();
    return dir;
}

FluidSystem<2> generated(Case& c)
{
    FluidSystem<2> s;
    s.gravity = Vec<2>(0.0, -9.81);
    generateParticles<2>(c.dict("system/particleDict"), c.dict("constant/physicalProperties"), s);
    return s;
}

struct State {
    Vec<2> x, v;
    Real rho;
};

// The one-process run, by fluid id.
std::map<Index, State> oneProcess(Case& c)
{
    FluidSystem<2> s = generated(c);
    WcsphSolver<2> solver(c, s);
    solver.initialise(false);
    for (int k = 0; k < steps; ++k) solver.step(solver.stableStep().dt);
    std::map<Index, State> out;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        out[s.fluid.id[i]] = {s.fluid.position[i], s.fluid.velocity[i], s.fluid.density[i]};
    }
    return out;
}

void expectSameAsOneProcess(const std::string& name, const std::string& schemes, Real haloSkin = 0.0)
{
    const Communicator& comm = Communicator::world();
    const fs::path dir = writeCase(name, schemes, comm);
    Case c(dir);
    const std::map<Index, State> reference = oneProcess(c);

    // Each process starts with every size-th particle (nothing to do with space), so the first
    // decomposition moves most of them.
    FluidSystem<2> s = generated(c);
    for (ParticleSet<2>* set : {&s.fluid, &s.wall}) {
        std::vector<std::size_t> mine;
        for (std::size_t i = comm.rank(); i < set->size(); i += std::size_t(comm.size())) mine.push_back(i);
        set->permute(mine);
    }
    // One kernel radius (plus the drift): the solver fills what a pair reads of a halo
    // particle's neighbours from its owner (SolverHalo.hpp).
    const Real radius = 2.0 * 1.3 * dx;
    const Real h = 1.3 * dx;
    DistributedSystem<2> distributed(s, radius + 0.5 * dx, DecompositionSettings::Method::Rcb, comm, haloSkin * h,
                                     radius);
    WcsphSolver<2> solver(c, s);
    solver.setHalo(&distributed);
    solver.initialise(false);
    long long haloSeen = 0;
    for (int k = 0; k < steps; ++k) {
        // A new halo holds other particles: the solver searches afresh.
        if (k > 0 && distributed.beforeStep()) solver.requestNeighbourRebuild();
        haloSeen += (long long)(s.fluid.size() - distributed.ownedFluid());
        Real v2 = 0.0, a2 = 0.0;
        distributed.maxima(v2, a2);
        solver.step(solver.stableStep(v2, a2).dt);
    }
    distributed.dropHalo();
    if (haloSkin > 0) {
        // The kept halo must have served most steps, and been rebuilt as the column moved.
        EXPECT_LT(distributed.rebuilds(), std::size_t(steps / 4)) << "halo rebuilds with skin " << haloSkin << " h";
        EXPECT_GT(distributed.rebuilds(), 1u) << "the column moved half the skin: the halo must have been rebuilt";
    } else {
        EXPECT_EQ(distributed.rebuilds(), std::size_t(steps));
    }

    Real vmax = 0.0;
    for (const auto& kv : reference) vmax = std::max(vmax, kv.second.v.norm());
    ASSERT_GT(vmax, 0.1) << "the column must be moving";
    std::size_t checked = 0;
    Real worst = 0.0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const auto it = reference.find(s.fluid.id[i]);
        ASSERT_NE(it, reference.end()) << "fluid id " << s.fluid.id[i];
        EXPECT_LT((s.fluid.position[i] - it->second.x).norm(), 1e-9) << name << " id " << s.fluid.id[i];
        EXPECT_LT((s.fluid.velocity[i] - it->second.v).norm(), 1e-9 * vmax) << name << " id " << s.fluid.id[i];
        EXPECT_NEAR(s.fluid.density[i], it->second.rho, 1e-9 * 1000.0) << name << " id " << s.fluid.id[i];
        worst = std::max(worst, (s.fluid.velocity[i] - it->second.v).norm() / vmax);
        ++checked;
    }
    EXPECT_GT(checked, 0u) << "process " << comm.rank() << " owns no fluid";
    EXPECT_EQ(comm.sum((long long)checked), (long long)reference.size()) << "every fluid particle owned once";
    EXPECT_GT(comm.sum(haloSeen), 0) << "no halo: the processes did not share the tank";
    worst = comm.max(worst);
    if (comm.master()) std::printf("%s on %d processes: largest velocity difference %.2g of max |v|\n", name.c_str(), comm.size(), worst);
    comm.barrier();
    if (comm.master()) fs::remove_all(dir);
}

} // namespace

TEST(MpiDistributedStep, FpmReverseWithTheRiemannDiffusionMatchesOneProcess)
{
    expectSameAsOneProcess("Fpm", "correction { type fpm; }\ncorrectedTerms (pressureGradient divergence);\n"
                                  "correctedForm reverse;\ndensityDiffusion { type riemann; }\n"
                                  "artificialViscosity { alpha 0.02; }\n");
}

TEST(MpiDistributedStep, FpmReverseWithAKeptHaloMatchesOneProcess)
{
    expectSameAsOneProcess("FpmKept",
                           "correction { type fpm; }\ncorrectedTerms (pressureGradient divergence);\n"
                           "correctedForm reverse;\ndensityDiffusion { type riemann; }\n"
                           "artificialViscosity { alpha 0.02; }\n",
                           0.2);
}

TEST(MpiDistributedStep, PlainWithDeltaSphMatchesOneProcess)
{
    expectSameAsOneProcess("Plain", "correction { type none; }\ndensityDiffusion { type deltaSPH; delta 0.1; }\n"
                                    "artificialViscosity { alpha 0.02; }\n");
}

// Load balancing by measured work: process 0 reports three times the others' work, an imbalance
// of 3P / (P + 2) > maxImbalance; each process multiplies its particles' cost factors by its
// work per unit of weight relative to the mean, and the next decomposition balances the
// weights so corrected: process 0's region costs 3P / (P + 2) a unit, so it ends with less than
// 1/P of the particles (a third on 2 processes: the cut moves to where the corrected weights of
// the old regions balance). With equal work afterwards nothing changes.
TEST(MpiDistributedStep, MeasuredWorkShrinksTheBusyProcess)
{
    const Communicator& comm = Communicator::world();
    const fs::path dir = writeCase("Balance", "correction { type none; }\n", comm);
    Case c(dir);
    FluidSystem<2> s = generated(c);
    if (!comm.master()) {
        s.fluid.resize(0);
        s.wall.resize(0);
    }
    DistributedSystem<2> d(s, 0.1, DecompositionSettings::Method::Rcb, comm, 0.0, 0.0, 1.2);
    auto share = [&](bool corrected) { // this process's part of the (corrected) weight
        Real mine = 0.0;
        for (std::size_t i = 0; i < s.fluid.size(); ++i) {
            if (s.fluid.integer("owner")[i] == comm.rank()) mine += 4.0 * (corrected ? s.fluid.scalar("cost")[i] : 1.0);
        }
        for (std::size_t i = 0; i < s.wall.size(); ++i) {
            if (s.wall.integer("owner")[i] == comm.rank()) mine += corrected ? s.wall.scalar("cost")[i] : 1.0;
        }
        return mine / comm.sum(mine);
    };
    const Real p = comm.size();
    EXPECT_NEAR(share(false), 1.0 / p, 0.01) << "balanced by weight at the start";
    d.addWork(comm.rank() == 0 ? 3.0 : 1.0);
    d.beforeStep();
    EXPECT_NEAR(d.imbalance(), 3.0 * p / (p + 2.0), 1e-12);
    EXPECT_EQ(d.rebalances(), 1u);
    EXPECT_NEAR(share(true), 1.0 / p, 0.01) << "balanced by the corrected weight: process " << comm.rank();
    const Real base = share(false);
    if (comm.rank() == 0) EXPECT_LT(base, 1.0 / p - 0.05) << "the busy process must shrink";
    if (comm.size() == 2) EXPECT_NEAR(base, comm.rank() == 0 ? 1.0 / 3.0 : 2.0 / 3.0, 0.01);
    d.addWork(1.0);
    d.beforeStep();
    EXPECT_NEAR(d.imbalance(), 1.0, 1e-12);
    EXPECT_EQ(d.rebalances(), 1u) << "no rebalancing below maxImbalance";
    EXPECT_NEAR(share(false), base, 0.005) << "the decomposition stays: process " << comm.rank();
    comm.barrier();
    if (comm.master()) fs::remove_all(dir);
}
