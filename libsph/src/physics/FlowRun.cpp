// The flow solvers' time loop (see FlowRun.hpp). Keywords: system/controlDict (TimeControl, and
// functions { }), constant/g `value (0 -9.81);`, system/particleDict `dx`.
#include "sph/physics/FlowRun.hpp"

#include "sph/case/TimeControl.hpp"
#include "sph/case/TimeName.hpp"
#include "sph/core/Error.hpp"
#include "sph/core/MemoryEstimate.hpp"
#include "sph/core/ThreadAdapter.hpp"
#include "sph/functionObjects/FunctionObject.hpp"
#include "sph/io/ParallelIO.hpp"
#include "sph/io/ParticleIO.hpp"
#include "sph/io/PvdSeries.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/Decomposition.hpp"
#include "sph/parallel/DistributedSystem.hpp"
#include "sph/particles/Periodicity.hpp"
#include "sph/physics/WcsphSolver.hpp"
#include "RunFunctions.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

int caseDimensionOf(Case& c)
{
    const Dictionary& d = c.dict("system/particleDict");
    const int dim = d.getOrDefault<int>("dimension", 2);
    if (dim < 1 || dim > 3) d.error("dimension", "dimension must be 1, 2 or 3");
    return dim;
}

namespace {

using Clock = std::chrono::steady_clock;

std::string formatSeconds(double s)
{
    char buf[64];
    if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
    else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
    else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    return buf;
}

template <int Dim>
std::string describe(const ParticleSet<Dim>& set, std::size_t i)
{
    std::ostringstream ss;
    ss.precision(6);
    ss << set.name() << " particle " << set.id[i] << " at (";
    for (int d = 0; d < Dim; ++d) ss << (d ? " " : "") << set.position[i][d];
    ss << ")";
    return ss.str();
}

// The guards around a step: the copy of the state before it into `keep`, the last good state,
// which step() makes in its first pass over the fluid (StepStartWork), and the scan of the state
// after it in its last pass (StepEndWork): no parallel regions of their own, and one copy of
// the fluid kept, not two. (beforeStep() copies the whole set instead where its layout has
// changed: the first step, a new field.) The scan finds the first violating particle by index,
// whatever the thread count and split; only that particle's message is built (violation()).
template <int Dim>
class GuardScan final : public StepEndWork {
public:
    GuardScan(const FluidSystem<Dim>& s, const WcsphSettings& st, ParticleSet<Dim>& keep)
        : s_(s), st_(st), copy_(s.fluid, keep)
    {
    }

    // Before the step, on one thread; then step(dt, this, copy()).
    void beforeStep()
    {
        copy_.inBlocks = copy_.keep.sameLayout(s_.fluid);
        if (!copy_.inBlocks) copy_.keep = s_.fluid;
    }
    StepStartWork* copy() { return &copy_; }

    void begin() override // the layout only: other threads may still be writing values
    {
        const auto& f = s_.fluid;
        neighbours_ = &f.integer("neighbours");
        first_ = f.size();
    }

    void block(std::size_t begin, std::size_t count) override // the scan (StepEndWork)
    {
        std::size_t k = begin;
        while (k < begin + count && finite(k) && !outsideBand(k) && !outsideDomain(k)) ++k;
        if (k < begin + count) {
#pragma omp critical(sphGuardFirst)
            first_ = std::min(first_, k);
        }
    }

    // The first guard that the scanned state violates, or nothing.
    std::optional<std::string> violation() const
    {
        const auto& f = s_.fluid;
        if (first_ >= f.size()) return std::nullopt;
        const std::size_t i = first_;
        if (!finite(i)) return "non-finite state (position, velocity or density is NaN or Inf) of " + describe(f, i);
        if (outsideBand(i)) {
            std::ostringstream ss;
            ss << "density " << f.density[i] << " (" << f.density[i] / s_.rho0 << " rho0) outside the guard band ("
               << st_.densityMin << " " << st_.densityMax << ") of " << describe(f, i);
            return ss.str();
        }
        return "particle left the domain (system/sphSolution guards/domain): " + describe(f, i);
    }

private:
    struct StateCopy final : StepStartWork {
        StateCopy(const ParticleSet<Dim>& from, ParticleSet<Dim>& to) : fluid(from), keep(to) {}
        void block(std::size_t begin, std::size_t count) override
        {
            if (inBlocks) keep.copyRange(fluid, begin, begin + count);
        }
        const ParticleSet<Dim>& fluid;
        ParticleSet<Dim>& keep;
        bool inBlocks = false;
    };

    bool finite(std::size_t i) const
    {
        const auto& f = s_.fluid;
        return f.position[i].allFinite() && f.velocity[i].allFinite() && std::isfinite(f.density[i]);
    }
    // The density band is a test of the bulk and the free surface: a splash (a droplet of a few
    // particles, fewer than splashNeighbours neighbours) may expand without failing the run.
    bool outsideBand(std::size_t i) const
    {
        const Real r = s_.fluid.density[i] / s_.rho0;
        return (r < st_.densityMin || r > st_.densityMax) && (*neighbours_)[i] >= st_.splashNeighbours;
    }
    bool outsideDomain(std::size_t i) const
    {
        if (!st_.hasDomain) return false;
        const auto& x = s_.fluid.position[i];
        for (int d = 0; d < Dim; ++d) {
            if (x[d] < st_.domainMin[std::size_t(d)] || x[d] > st_.domainMax[std::size_t(d)]) return true;
        }
        return false;
    }

    const FluidSystem<Dim>& s_;
    const WcsphSettings& st_;
    StateCopy copy_;
    const std::vector<int>* neighbours_ = nullptr;
    std::size_t first_ = 0;
};

template <int Dim>
Vec<Dim> readGravity(Case& c)
{
    if (!c.has("constant/g")) return Vec<Dim>::Zero();
    const Dictionary& g = c.dict("constant/g");
    const auto v = g.get<std::vector<Real>>("value");
    if (v.size() != std::size_t(Dim)) {
        g.error("value", "Gravity must have " + std::to_string(Dim) + " components in a "
                             + std::to_string(Dim) + "D case");
    }
    g.checkUnknownKeys({"dimensions"});
    Vec<Dim> out;
    for (int d = 0; d < Dim; ++d) out[d] = v[std::size_t(d)];
    return out;
}

// What -parallel runs do not do yet (sph/parallel/DistributedSystem.hpp): an error naming the
// entry, before anything is decomposed.
template <int Dim>
void checkParallelSupport(Case& c, const FluidSystem<Dim>& s, bool surfaceTension, const WcsphSolver<Dim>& solver)
{
    const Dictionary& schemes = c.dict("system/sphSchemes");
    if (solver.readsReversePairWeights()) {
        schemes.error("correctedForm",
                      "correction '" + solver.correction().type() + "' builds per-pair weights, and a conservative "
                          "correctedForm reads the reverse pair's weight, which a halo particle has not: not "
                          "yet available in -parallel runs",
                      "correctedForm nonConservative, or a correction with compact operators (cspm "
                      "kernelGradientCorrection fpm kgf)");
    }
    if (const Dictionary* d = schemes.findSubDict("shifting")) {
        if (d->getOrDefault<std::string>("type", "none") != "none") {
            d->error("type", "particle shifting is not yet available in -parallel runs",
                     "run without -parallel, or with shifting { type none; }");
        }
    }
    if (surfaceTension) throw Error("-parallel: surface tension is not yet available in parallel runs");
    if (s.periodic.any()) {
        c.dict("system/particleDict").error("periodic", "periodic domains are not yet available in -parallel runs");
    }
}

} // namespace

// The End line's part on a parallel run's halo and load balance.
template <int Dim>
std::string haloReport(const DistributedSystem<Dim>& d)
{
    std::ostringstream ss;
    ss.precision(3);
    ss << ", " << d.rebuilds() << " halo rebuilds";
    if (d.imbalance() > 0) ss << "; work max/mean " << d.imbalance() << " at the last, rebalanced " << d.rebalances() << " times";
    return ss.str();
}

template <int Dim>
RunSummary runFlow(Case& c, const std::string& application, const SurfaceForceFactory<Dim>& surfaceForce)
{
    TimeControl time(c);
    FluidSystem<Dim> s;
    s.dx = c.dict("system/particleDict").get<Real>("dx");
    s.periodic = readPeriodicity<Dim>(c.dict("system/particleDict"), s.dx);
    s.gravity = readGravity<Dim>(c);

    // Initial state: the start time directory, or the latest one for a restart.
    // (A parallel run writes fluid.pvtp and its pieces instead of fluid.vtp.)
    const std::string startDir = time.startDirectory(c, std::vector<std::string>{"fluid.vtp", "fluid.pvtp"});
    // Before reading: stop if it cannot fit (MemoryEstimate.hpp), and whether pairData auto
    // recomputes.
    const bool recompute = checkRunMemory(c, application, startDir, Dim,
                                          WcsphSolver<Dim>::pairDataOptions(c, bool(surfaceForce)));
    const std::filesystem::path fluidFile = stateFile(c.path(startDir), "fluid");
    const std::filesystem::path wallFile = stateFile(c.path(startDir), "wall");
    s.time = readState(fluidFile, s.fluid);
    if (std::filesystem::exists(wallFile)) readState(wallFile, s.wall);
    const bool restart = time.restartRequested() && std::abs(s.time - time.startTime()) > 1e-12;
    if (s.fluid.size() == 0) throw Error(startDir + "/" + fluidFile.filename().string() + " holds no particles");

    WcsphSolver<Dim> solver(c, s);
    solver.setAutoRecompute(recompute);
    std::unique_ptr<SurfaceForce<Dim>> surface;
    if (surfaceForce) surface = surfaceForce(c, s);
    if (surface) solver.setSurfaceForce(surface.get());
    // -parallel (mpirun): the master's particles are decomposed over the processes, each steps
    // its own plus a halo (sph/parallel/DistributedSystem.hpp).
    const Communicator& comm = Communicator::world();
    std::unique_ptr<DistributedSystem<Dim>> distributed;
    const Real radius = solver.kernel().support() * solver.h();
    if (comm.size() > 1) {
        const DecompositionSettings d = readDecomposition(c, comm.size());
        checkParallelSupport(c, s, bool(surface), solver);
        if (!comm.master()) {
            s.fluid.resize(0);
            s.wall.resize(0);
        }
        distributed = std::make_unique<DistributedSystem<Dim>>(s, radius + 0.5 * s.dx, d.method, comm,
                                                               d.haloSkin * solver.h(), radius, d.maxImbalance);
        solver.setHalo(distributed.get()); // its layout (owned, then halo) is the distributed system's
    }
    solver.initialise(restart && s.fluid.hasVector("acceleration") && s.fluid.hasScalar("densityRate"));
    FunctionObjectContext ctx;
    ctx.caseRoot = c.root();
    ctx.startTime = s.time;
    ctx.startTimeName = time.timeName(s.time);
    ctx.restart = restart;
    ctx.dimension = Dim;
    RunFunctions<Dim> functions(c, ctx, s, distributed.get(), radius, comm);
    // Every keyword of the files the solver owns must have been read by now.
    c.controlDict().checkUnknownKeys({"application", "libs", "functions"});
    c.dict("system/sphSchemes").checkUnknownKeys({});
    c.dict("constant/physicalProperties").checkUnknownKeys({});
    if (c.has("system/sphSolution")) c.dict("system/sphSolution").checkUnknownKeys({});

    // The series are the master's alone: every process rewriting the same .pvd raced on its
    // temporary file.
    PvdSeries fluidPvd(c.root(), "fluid"), wallPvd(c.root(), "wall");
    if (comm.master()) {
        fluidPvd.load();
        wallPvd.load();
        fluidPvd.truncateAfter(s.time);
        wallPvd.truncateAfter(s.time);
    }
    // Walls first: fluid.vtp is what makes a time directory a restart point (startFrom
    // latestTime looks for it), so a run killed between the two files never leaves a directory
    // that would restart without its walls. A parallel run writes each process's owned particles
    // as a piece and the master the .pvtp that lists them (sph/io/ParallelIO.hpp, collective);
    // the other kind's file of the same set in that directory goes (a stale one would be read).
    auto writeState = [&](FluidSystem<Dim>& w) {
        const std::string name = time.timeName(w.time);
        const std::string kind = distributed ? ".pvtp" : ".vtp", other = distributed ? ".vtp" : ".pvtp";
        auto write = [&](const std::string& set, ParticleSet<Dim>& p, PvdSeries& pvd) {
            if (distributed) writePvtp(c.path(name), set, p, w.time, comm);
            else writeVtp(c.path(name + "/" + set + ".vtp"), p, w.time);
            if (!comm.master()) return;
            std::error_code ignored;
            std::filesystem::remove(c.path(name + "/" + set + other), ignored);
            pvd.add(w.time, name + "/" + set + kind);
        };
        if (comm.sum((long long)w.wall.size()) > 0) write("wall", w.wall, wallPvd);
        write("fluid", w.fluid, fluidPvd);
    };
    // What a parallel run writes: each process's own particles.
    FluidSystem<Dim> owned;
    auto pieces = [&]() -> FluidSystem<Dim>& {
        if (!distributed) return s;
        owned = distributed->owned();
        return owned;
    };

    std::vector<long long> counts{(long long)s.fluid.size(), (long long)s.wall.size()};
    if (distributed) {
        counts = {(long long)distributed->ownedFluid(), (long long)distributed->ownedWall()};
        comm.sum(counts);
    }
    const std::size_t nFluid = std::size_t(counts[0]), nParticles = std::size_t(counts[0] + counts[1]);
    std::cout << application << ": " << Dim << "D, " << nFluid << " fluid + " << nParticles - nFluid
              << " wall particles" << (distributed ? " on " + std::to_string(comm.size()) + " processes" : std::string())
              << ", dx " << s.dx << ", h " << solver.h() << " (" << solver.kernel().support()
              << "h support)\n"
              << "  kernel " << c.dict("system/sphSchemes").subDict("kernel").get<std::string>("type")
              << ", correction " << solver.correction().type() << ", c0 " << solver.eos().c0() << " m/s"
              << (restart ? ", restart" : "") << " from time " << startDir << "\n";
    if (distributed) std::cout << distributed->summary(); // collective
    functions.execute();

    RunSummary summary;
    const auto start = Clock::now();
    const Real t0 = s.time;
    const Real logInterval = (time.endTime() - time.startTime()) / 100.0;
    Real nextLog = t0;
    // The last good state, which the guards restore: the state before each step.
    ParticleSet<Dim> lastGood = s.fluid;
    Real lastGoodTime = s.time;
    GuardScan<Dim> guard(s, solver.settings(), lastGood);
    // Fewer threads while the cores are shared with other work (ThreadAdapter.hpp); the results
    // do not depend on the count.
#ifdef _OPENMP
    ThreadAdapter threads(omp_get_max_threads(), adaptiveThreads());
#else
    ThreadAdapter threads(1, false);
#endif
    while (s.time < time.endTime() - 1e-12 * time.writeInterval()) {
        threads.apply();
        const auto stepStart = threads.enabled() ? Clock::now() : Clock::time_point{};
        const double cpuStart = threads.enabled() ? ThreadAdapter::processCpuSeconds() : 0.0;
        StepReport rep;
        if (distributed) {
            // The first halo came with the set-up; a new one holds other particles.
            if (summary.steps > 0 && distributed->beforeStep()) solver.requestNeighbourRebuild();
            Real v2 = 0.0, a2 = 0.0;
            distributed->maxima(v2, a2);
            rep = solver.stableStep(v2, a2);
        } else {
            rep = solver.stableStep();
        }
        Real target = 0.0;
        bool landed = false;
        const Real dtStable = rep.dt;
        rep.dt = time.clip(s.time, rep.dt, target, landed);
        if (dtStable < solver.settings().minDeltaT) {
            writeState(pieces());
            std::ostringstream ss;
            ss << "Stability guard at time " << s.time << ": time step " << dtStable << " (" << rep.limit
               << " limit) below minDeltaT " << solver.settings().minDeltaT
               << " (system/sphSolution guards); state written to " << time.timeName(s.time) << "/";
            throw Error(ss.str());
        }
        guard.beforeStep();
        lastGoodTime = s.time;
        const auto work = distributed ? Clock::now() : Clock::time_point{};
        solver.step(rep.dt, &guard, guard.copy());
        if (distributed) distributed->addWork(std::chrono::duration<double>(Clock::now() - work).count());
        if (landed) s.time = target; // output times come from the write index, not the sum of steps
        ++summary.steps;
        summary.interactions += Real(solver.pairs());
        std::optional<std::string> bad = guard.violation();
        if (distributed && comm.max(Real(bad ? 1 : 0)) > 0 && !bad) bad = "on another process (see its log)";
        if (bad) {
            const Real failed = s.time;
            s.fluid = std::move(lastGood);
            s.time = lastGoodTime;
            writeState(pieces());
            std::ostringstream ss;
            ss << "Stability guard in the step from time " << lastGoodTime << " to " << failed << ": " << *bad
               << ". The last good state (time " << lastGoodTime << ") is in " << time.timeName(lastGoodTime)
               << "/ and " << fluidPvd.path().filename().string();
            throw Error(ss.str());
        }
        functions.execute();
        if (threads.enabled()) {
            const std::string changed = threads.record(std::chrono::duration<double>(Clock::now() - stepStart).count(),
                                                       ThreadAdapter::processCpuSeconds() - cpuStart);
            if (!changed.empty()) std::printf("%s\n", changed.c_str());
        }
        if (landed) {
            writeState(pieces()); // an output time, or the end time
            functions.flush(); // a restart from here finds every row before it
            solver.requestNeighbourRebuild(); // a restart from here searches afresh too
        }
        if (s.time >= nextLog || landed) {
            const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
            const double remaining = elapsed * (time.endTime() - s.time) / std::max(s.time - t0, 1e-300);
            std::printf("Time = %-10.6g dt = %.4g (%s%s)  step %lld  %zu particles  elapsed %s  remaining %s\n",
                        s.time, rep.dt, rep.limit.c_str(), landed ? ", output" : "", static_cast<long long>(s.step),
                        nParticles, formatSeconds(elapsed).c_str(), formatSeconds(remaining).c_str());
            std::fflush(stdout);
            while (nextLog <= s.time) nextLog += logInterval;
        }
    }
    summary.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    summary.particleSteps = Real(nParticles) * Real(summary.steps);
    std::printf("End: %lld steps in %s: %.3g particle-steps/s, %.3g interactions/s; %zu neighbour searches%s;"
                " fallbacks at the end: %d\n",
                static_cast<long long>(summary.steps), formatSeconds(summary.wallSeconds).c_str(),
                summary.particleSteps / std::max(summary.wallSeconds, 1e-300),
                summary.interactions / std::max(summary.wallSeconds, 1e-300), solver.neighbourRebuilds(),
                distributed ? haloReport(*distributed).c_str() : "", [&] {
                    int n = 0;
                    for (int l : s.fluid.integer("fallbackLevel")) n += l > 0;
                    return n;
                }());
    return summary;
}

template SPH_EXPORT RunSummary runFlow<1>(Case&, const std::string&, const SurfaceForceFactory<1>&);
template SPH_EXPORT RunSummary runFlow<2>(Case&, const std::string&, const SurfaceForceFactory<2>&);
template SPH_EXPORT RunSummary runFlow<3>(Case&, const std::string&, const SurfaceForceFactory<3>&);

} // namespace sph
