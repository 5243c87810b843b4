// Weakly compressible SPH solver core (see WcsphSolver.hpp for the equations and choices).
// Keywords: constant/physicalProperties rho0, mu, equationOfState {...};
// system/sphSchemes kernel {...}, correction {...}, correctedTerms (divergence densityGradient
// pressureGradient), densityDiffusion { type deltaSPH | molteniColagrossi | none; delta 0.1; },
// artificialViscosity { alpha 0.02; walls yes; }; system/sphSolution timeStep { cfl maxDeltaT viscousNumber forceNumber },
// guards { minDeltaT density (min max) domain { min (...); max (...); } }.
#include "sph/physics/WcsphSolver.hpp"

#include "core/ThreadBlocks.hpp"
#include "corrections/LocalApproximations.hpp"
#include "sph/core/Error.hpp"
#include "sph/physics/ParticleShifting.hpp"
#include "sph/physics/SurfaceForce.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace sph {

namespace {
// Pair loops give each thread one contiguous block of the cell-sorted particles, which keeps its
// memory local (at dx 0.01 on 2 threads, fpm, from t = 0.3 s: equal blocks 2.78 M
// particle-steps/s, guided 2.74, static chunks of 64 2.66, dynamic chunks of 32 2.51). The heavy
// ones size the blocks by the threads' timings (ThreadBalance): equal blocks left one thread
// waiting 10-25% of the momentum and continuity passes, from the cost varying along the range
// and from unequal vCPU speeds; balanced, 8% more particle-steps/s on 2 threads (8 interleaved
// pairs) and the same instructions on one.

void readSettings(Case& c, WcsphSettings& st, Real& rho0, Real& mu)
{
    const Dictionary& props = c.dict("constant/physicalProperties");
    rho0 = props.get<Real>("rho0");
    mu = props.getOrDefault<Real>("mu", 0.0);
    if (!(rho0 > 0)) props.error("rho0", "rho0 must be positive");
    if (mu < 0) props.error("mu", "mu must not be negative");

    const Dictionary& schemes = c.dict("system/sphSchemes");
    if (const Dictionary* d = schemes.findSubDict("densityDiffusion")) {
        const std::string type =
            d->getChoice("type", {"none", "deltaSPH", "molteniColagrossi", "riemann"}, "deltaSPH");
        st.diffusion = type == "none"                ? WcsphSettings::Diffusion::None
                       : type == "deltaSPH"          ? WcsphSettings::Diffusion::DeltaSph
                       : type == "molteniColagrossi" ? WcsphSettings::Diffusion::MolteniColagrossi
                                                     : WcsphSettings::Diffusion::Riemann;
        if (st.diffusion == WcsphSettings::Diffusion::Riemann) {
            d->checkUnknownKeys({"type"});
        } else {
            st.delta = d->getOrDefault<Real>("delta", 0.1);
            if (st.delta < 0) d->error("delta", "delta must not be negative");
            d->checkUnknownKeys();
        }
    }
    if (const Dictionary* d = schemes.findSubDict("artificialViscosity")) {
        const std::string type = d->getChoice("type", {"monaghan", "riemann"}, "monaghan");
        if (type == "riemann") {
            st.viscosity = WcsphSettings::Viscosity::Riemann;
            st.eta = d->getOrDefault<Real>("eta", 3.0);
            if (!(st.eta > 0)) d->error("eta", "eta must be positive");
        } else {
            st.alpha = d->get<Real>("alpha");
            if (st.alpha < 0) d->error("alpha", "alpha must not be negative");
        }
        // walls no: fluid pairs only. The walls' no-slip velocity in Monaghan's term is a friction
        // that slows a surge along the floor (the wall-pressure dam break's impact, alpha 0.1:
        // 18% late with wall pairs, 0.4% early without); DualSPHysics's ViscoBoundFactor 0.
        st.alphaWalls = d->getOrDefault<bool>("walls", true);
        d->checkUnknownKeys({});
    }
    // Which derivatives the correction is applied to (see WcsphSolver.hpp).
    if (schemes.found("correctedTerms")) {
        st.correctDivergence = st.correctDensityGradient = st.correctPressureGradient = false;
        static const std::vector<std::string> valid{"divergence", "densityGradient", "pressureGradient", "viscosity"};
        for (const std::string& t : schemes.get<std::vector<std::string>>("correctedTerms")) {
            if (t == "divergence") st.correctDivergence = true;
            else if (t == "densityGradient") st.correctDensityGradient = true;
            else if (t == "pressureGradient") st.correctPressureGradient = true;
            else if (t == "viscosity") st.correctViscosity = true;
            else schemes.error("correctedTerms", "Unknown corrected term '" + t + "'",
                               "valid: divergence densityGradient pressureGradient viscosity" + didYouMean(t, valid));
        }
    }

    // The Riemann diffusion reads no density gradient (delta-SPH's term does): with it, the
    // default correctedTerms leaves the density gradient out, and naming it is an error.
    if (st.diffusion == WcsphSettings::Diffusion::Riemann && st.correctDensityGradient) {
        if (schemes.found("correctedTerms")) {
            schemes.error("correctedTerms", "densityGradient is read by densityDiffusion deltaSPH only",
                          "with densityDiffusion { type riemann; } leave it out, e.g. correctedTerms "
                          "(pressureGradient divergence)");
        }
        st.correctDensityGradient = false;
    }

    st.plainBelowLambda = schemes.getOrDefault<Real>("plainBelowLambda", 0.0);
    if (!(st.plainBelowLambda >= 0 && st.plainBelowLambda <= 1)) {
        schemes.error("plainBelowLambda", "plainBelowLambda must be in [0, 1] (0: off)");
    }
    const std::string form = schemes.getChoice("correctedForm", {"nonConservative", "adjoint", "reverse"},
                                               "nonConservative");
    st.form = form == "adjoint"   ? WcsphSettings::Form::Adjoint
              : form == "reverse" ? WcsphSettings::Form::Reverse
                                  : WcsphSettings::Form::NonConservative;

    if (!c.has("system/sphSolution")) return;
    const Dictionary& sol = c.dict("system/sphSolution");
    if (const Dictionary* d = sol.findSubDict("neighbourSearch")) {
        st.skin = d->getOrDefault<Real>("skin", st.skin);
        if (!(st.skin >= 0 && st.skin <= 2)) d->error("skin", "skin must be in [0, 2] (units of h)");
        const std::string pairData = d->getChoice("pairData", {"auto", "stored", "recomputed"}, "auto");
        st.pairData = pairData == "stored"       ? WcsphSettings::PairStorage::Stored
                      : pairData == "recomputed" ? WcsphSettings::PairStorage::Recomputed
                                                 : WcsphSettings::PairStorage::Auto;
        d->checkUnknownKeys({});
    }
    if (const Dictionary* d = sol.findSubDict("timeStep")) {
        st.cfl = d->getOrDefault<Real>("cfl", st.cfl);
        st.viscousNumber = d->getOrDefault<Real>("viscousNumber", st.viscousNumber);
        st.forceNumber = d->getOrDefault<Real>("forceNumber", st.forceNumber);
        st.maxDeltaT = d->getOrDefault<Real>("maxDeltaT", st.maxDeltaT);
        if (!(st.cfl > 0)) d->error("cfl", "cfl must be positive");
        if (!(st.viscousNumber > 0)) d->error("viscousNumber", "viscousNumber must be positive");
        if (!(st.forceNumber > 0)) d->error("forceNumber", "forceNumber must be positive");
        if (!(st.maxDeltaT > 0)) d->error("maxDeltaT", "maxDeltaT must be positive");
        d->checkUnknownKeys({});
    }
    if (const Dictionary* d = sol.findSubDict("guards")) {
        st.minDeltaT = d->getOrDefault<Real>("minDeltaT", st.minDeltaT);
        st.splashNeighbours = d->getOrDefault<int>("splashNeighbours", st.splashNeighbours);
        if (!(st.minDeltaT > 0)) d->error("minDeltaT", "minDeltaT must be positive");
        if (d->found("density")) {
            const auto band = d->get<std::vector<Real>>("density");
            if (band.size() != 2 || !(band[0] < 1.0 && band[1] > 1.0)) {
                d->error("density", "density must be (min max) with min < 1 < max (relative to rho0)");
            }
            st.densityMin = band[0];
            st.densityMax = band[1];
        }
        if (const Dictionary* dom = d->findSubDict("domain")) {
            st.hasDomain = true;
            st.domainMin = dom->get<std::vector<Real>>("min");
            st.domainMax = dom->get<std::vector<Real>>("max");
            for (std::size_t k = 0; k < std::min(st.domainMin.size(), st.domainMax.size()); ++k) {
                if (!(st.domainMin[k] < st.domainMax[k])) dom->error("max", "domain max must be larger than min");
            }
            dom->checkUnknownKeys({});
        }
        d->checkUnknownKeys({});
    }
}

template <class F>
void dispatchBool(bool b, F&& f)
{
    if (b) f(std::true_type{});
    else f(std::false_type{});
}

template <class F>
void dispatchGradient(int mode, F&& f)
{
    if (mode == 2) f(std::integral_constant<int, 2>{});
    else if (mode == 1) f(std::integral_constant<int, 1>{});
    else f(std::integral_constant<int, 0>{});
}

// Targets per block in the pair-building loops: a block's pairs (~25 a target) stay in cache
// between the passes over them (the fill, the batched kernel call, the sums).
constexpr Index pairBlock = 64;

// The blocks of pairBlock targets of a pair list (CSR offsets): the units that the pair-building
// passes share out between the threads. They do not depend on the thread count.
std::size_t pairBlocks(const std::vector<Index>& offsets)
{
    const std::size_t targets = offsets.empty() ? 0 : offsets.size() - 1;
    return (targets + std::size_t(pairBlock) - 1) / std::size_t(pairBlock);
}

// body(i0, i1, k0, k1, a, b) for the blocks [firstBlock, firstBlock + blocks) of a pair list:
// targets [i0, i1) with pairs [k0, k1); a and b are the calling thread's scratch arrays, sized
// k1 - k0 and kept between its blocks, for values that live only as long as the block
// (distances, kernel values).
template <class Body>
void forPairBlocks(const std::vector<Index>& offsets, std::size_t firstBlock, std::size_t blocks, const Body& body)
{
    const std::size_t targets = offsets.empty() ? 0 : offsets.size() - 1;
    std::vector<Real> a, b;
    for (std::size_t block = firstBlock; block < firstBlock + blocks; ++block) {
        const std::size_t i0 = block * std::size_t(pairBlock);
        const std::size_t i1 = std::min(targets, i0 + std::size_t(pairBlock));
        const std::size_t k0 = std::size_t(offsets[i0]), k1 = std::size_t(offsets[i1]);
        a.resize(k1 - k0);
        b.resize(k1 - k0);
        body(i0, i1, k0, k1, a, b);
    }
}

} // namespace

template <int Dim>
WcsphSolver<Dim>::WcsphSolver(Case& c, FluidSystem<Dim>& system) : s_(system)
{
    readSettings(c, settings_, settings_.rho0, settings_.mu);
    s_.rho0 = settings_.rho0;
    const Dictionary& props = c.dict("constant/physicalProperties");
    eos_ = EquationOfState::New(props.subDict("equationOfState"), settings_.rho0);
    const Dictionary& schemes = c.dict("system/sphSchemes");
    kernel_ = Kernel::New(schemes.subDict("kernel"), Dim);
    correction_ = Correction::New(schemes.subDict("correction"));
    if (!correction_->usesMatrices() && (settings_.correctDivergence || settings_.correctPressureGradient)) {
        // Plain SPH has no corrected operators to give; densityGradient, the default, stays a no-op.
        schemes.error("correctedTerms",
                      "Correction '" + correction_->type() + "' (plain SPH) cannot provide a corrected "
                          + std::string(settings_.correctPressureGradient ? "pressureGradient" : "divergence"),
                      "select a matrix correction (cspm kernelGradientCorrection fpm kgf dsph dfpm kgfDsph) or "
                      "leave the term out, e.g. correctedTerms (densityGradient)");
    }
    if (const Dictionary* d = schemes.findSubDict("shifting")) shifting_ = ParticleShifting::New(*d);
    if (settings_.pairData == WcsphSettings::PairStorage::Recomputed) {
        // What reads the stored pair arrays, named where the case selects it.
        const Dictionary& search = c.dict("system/sphSolution").subDict("neighbourSearch");
        const bool perPairWeights = correction_->buildsPairWeights();
        if (perPairWeights || (shifting_ && shifting_->active())) {
            search.error("pairData",
                         "pairData recomputed: " + std::string(perPairWeights ? "correction '" + correction_->type()
                                                                                    + "' builds per-pair weights"
                                                                              : "the shifting model reads")
                             + " from stored pair data",
                         "valid here: stored, or auto (stored for this case)");
        }
    }
    if (settings_.hasDomain && (settings_.domainMin.size() != Dim || settings_.domainMax.size() != Dim)) {
        throw Error("system/sphSolution guards/domain: min and max need " + std::to_string(Dim) + " components");
    }
    if (!(s_.dx > 0)) throw Error("The particle spacing dx is not set (system/particleDict dx)");
    h_ = kernel_->hOverDx() * s_.dx;
    radius_ = kernel_->radius(h_);
    skin_ = settings_.skin * h_;
    periodic_ = s_.periodic.any();
    for (int d = 0; d < Dim; ++d) {
        if (s_.periodic.periodic[std::size_t(d)] && !(s_.periodic.length[d] >= 2.0 * (radius_ + skin_))) {
            throw Error("system/particleDict domain: the period " + std::to_string(s_.periodic.length[d])
                        + " along axis " + std::to_string(d) + " is shorter than twice the search radius "
                        + std::to_string(radius_ + skin_) + " (kernel radius + skin): a pair would "
                        "interact through two images; enlarge the domain or refine dx");
        }
    }
    s_.fluid.h.assign(s_.fluid.size(), h_);
    s_.wall.h.assign(s_.wall.size(), h_);
}

template <int Dim>
WcsphSolver<Dim>::~WcsphSolver() = default;

template <int Dim>
void WcsphSolver<Dim>::setSurfaceForce(SurfaceForce<Dim>* f)
{
    if (f && settings_.pairData == WcsphSettings::PairStorage::Recomputed) {
        throw Error("system/sphSolution neighbourSearch/pairData: recomputed, but surface tension reads "
                    "stored pair data; valid here: stored, or auto (stored with surface tension)");
    }
    surface_ = f;
}

template <int Dim>
void WcsphSolver<Dim>::setHalo(const SolverHalo* halo)
{
    if (halo) {
        if (readsReversePairWeights()) {
            throw Error("-parallel: correction '" + correction_->type() + "' builds per-pair weights, and the "
                        "conservative correctedForm reads each pair's reverse weight, from the neighbour's "
                        "list, which a halo particle does not have");
        }
        if (shiftingActive()) throw Error("-parallel: particle shifting is not yet available");
        if (surface_) throw Error("-parallel: surface tension is not yet available");
        keepOrder_ = true;
    }
    halo_ = halo;
}

template <int Dim>
bool WcsphSolver<Dim>::needsNeighbourOperators() const
{
    // The conservative pressure forces read b_ji, the reverse form's divergence too.
    const bool matrices = correction_->usesMatrices();
    return matrices && ((settings_.correctPressureGradient && settings_.form != WcsphSettings::Form::NonConservative)
                        || (settings_.correctDivergence && settings_.form == WcsphSettings::Form::Reverse));
}

template <int Dim>
bool WcsphSolver<Dim>::readsReversePairWeights() const
{
    return correction_->buildsPairWeights() && needsNeighbourOperators();
}

template <int Dim>
bool WcsphSolver<Dim>::usesWallSlip() const
{
    // The walls' tangential fluid velocity: for the corrected divergence and the Riemann viscosity.
    const bool riemannWalls = settings_.viscosity == WcsphSettings::Viscosity::Riemann && settings_.alphaWalls;
    return (correction_->usesMatrices() && settings_.correctDivergence) || riemannWalls;
}

template <int Dim>
PairDataOptions WcsphSolver<Dim>::pairDataOptions(Case& c, bool surfaceTension)
{
    // What the constructor and canRecompute() will decide, from the case alone (before reading
    // the particles): the same settings, correction and shifting model.
    WcsphSettings st;
    readSettings(c, st, st.rho0, st.mu);
    if (st.pairData == WcsphSettings::PairStorage::Stored) return PairDataOptions::Stored;
    if (st.pairData == WcsphSettings::PairStorage::Recomputed) return PairDataOptions::Recomputed;
    const Dictionary& schemes = c.dict("system/sphSchemes");
    const auto correction = Correction::New(schemes.subDict("correction"));
    const Dictionary* shifting = schemes.findSubDict("shifting");
    const bool perPairWeights = correction->buildsPairWeights();
    if (surfaceTension || perPairWeights || (shifting && ParticleShifting::New(*shifting)->active())) {
        return PairDataOptions::Stored;
    }
    return PairDataOptions::Either;
}

template <int Dim>
bool WcsphSolver<Dim>::canRecompute() const
{
    // The pair loops here take a target's pairs from pairsOf; the per-pair weights of a correction
    // without compact operators, the shifting model and surface tension read the stored arrays.
    return !surface_ && !shiftingActive() && (!corrected_ || correction_->providesOperators());
}

template <int Dim>
void WcsphSolver<Dim>::initialise(bool ratesFromState)
{
    if (!s_.wall.position.empty() && !keepOrder_) sortByCell(s_.wall, radius_ + skin_);
    rebuild_ = true;
    // The solver's own fields exist from the start (sized with the set, zero until computed).
    for (const char* field : {"densityRate", "kernelSum"}) s_.fluid.scalar(field);
    for (const char* field : {"fallbackLevel", "neighbours"}) s_.fluid.integer(field);
    if (shiftingActive()) s_.fluid.integer("freeSurface");
    s_.fluid.vector("acceleration");
    // A restart reads the rates of the step that wrote the state; a new run computes them.
    if (!ratesFromState) evaluateRates();
    else fluidPressures();
}

template <int Dim>
void WcsphSolver<Dim>::fluidPressures()
{
    // One batched call of the equation of state per thread.
    auto& f = s_.fluid;
    inThreadBlocks(f.size(), parallelThreshold, [&](std::size_t first, std::size_t count) {
        eos_->pressures(count, f.density.data() + first, f.pressure.data() + first);
    });
}

template <int Dim>
StepReport WcsphSolver<Dim>::stableStep() const
{
    const auto& v = s_.fluid.velocity;
    const auto& a = s_.fluid.vector("acceleration");
    // The maxima of the last step's end state, which step() took in its last pass.
    Real vmax2 = maxima_.v2, amax2 = maxima_.a2;
    if (maxima_.step != s_.step) {
        vmax2 = amax2 = 0.0;
        const Index nf = Index(v.size());
#pragma omp parallel for reduction(max : vmax2, amax2) schedule(static) if (nf >= parallelThreshold)
        for (Index i = 0; i < nf; ++i) {
            vmax2 = std::max(vmax2, v[std::size_t(i)].squaredNorm());
            amax2 = std::max(amax2, a[std::size_t(i)].squaredNorm());
        }
    }
    return stableStep(vmax2, amax2);
}

template <int Dim>
StepReport WcsphSolver<Dim>::stableStep(Real vmax2, Real amax2) const
{
    StepReport r{settings_.cfl * h_ / (eos_->c0() + std::sqrt(vmax2)), "cfl"};
    const Real nu = settings_.mu / settings_.rho0;
    if (nu > 0) {
        const Real dv = settings_.viscousNumber * h_ * h_ / nu;
        if (dv < r.dt) r = {dv, "viscous"};
    }
    if (amax2 > 0) {
        const Real df = settings_.forceNumber * std::sqrt(h_ / std::sqrt(amax2));
        if (df < r.dt) r = {df, "force"};
    }
    if (surface_) {
        const Real dc = surface_->stableStep(settings_.rho0, h_);
        if (dc < r.dt) r = {dc, "capillary"};
    }
    if (settings_.maxDeltaT < r.dt) r = {settings_.maxDeltaT, "maxDeltaT"};
    return r;
}

template <int Dim>
void WcsphSolver<Dim>::step(Real dt, StepEndWork* atEnd, StepStartWork* atStart)
{
    // Drift-kick-drift (position Verlet) with the density staggered as in Zhang, Rezavand & Hu
    // (2020): one neighbour search per step, the momentum pass at the mid-point configuration
    // with the mid-point density, then the continuity pass with the new velocity.
    //
    // The passes run in two parallel regions instead of one region each (issue #17): a region
    // wakes the thread team (a futex wake-up when the partner went to sleep in the serial gap
    // before it) and ends in a join, where the faster thread waits. Inside a region, a barrier
    // stands only where a pass reads what other threads wrote in the pass before; passes that
    // read only their own particles' results run on the same block without one. A library call
    // that opens parallel regions of its own ends a region (nested, it would run on one thread):
    //   region 1: the first half-drift with the source arrays | the wall pressure and the pair
    //             count | the pair fill (preparePasses); a neighbour search ends the region
    //             after the drift, and the source arrays follow it in a region of their own;
    //   the correction's operators (correct(): a virtual call, its own region);
    //   region 2: momentum with the kick | continuity with the second half-drift, the end
    //             pressures, the maxima of |v| and |a| for the next stableStep() and the
    //             caller's atEnd work (finishPasses); surface tension ends the region after the
    //             momentum pass, and the kick and the rest follow in a region of their own.
    // ('|': a barrier.) Each pass, or pair of passes on one block, runs on the thread's block of
    // its ThreadBalance, and which thread computes a particle never changes its result: the
    // results are those of the passes in regions of their own, to the bit, on any thread count.
    lookUpFields();
    const std::size_t nf = s_.fluid.size();
    const bool parallel = Index(nf) >= parallelThreshold;
    const Real half = 0.5 * dt;
    // A search for certain (after an output, at the start), or if a particle has moved too far
    // since the last one, which the drift measures.
    const bool searchCertain = searchRequired();
    beginPrepare();
    Real moved2 = 0.0;
#pragma omp parallel if (parallel)
    {
        Real mine = 0.0;
        // The source arrays of the particles just drifted, on the same block. A search re-sorts
        // the particles: the source arrays then follow it.
        driftBalance_.share(nf, [&](std::size_t first, std::size_t count) {
            if (atStart) atStart->block(first, count); // before the drift changes the block
            mine = driftPass(first, count, half, !searchCertain);
            if (!searchCertain) sourcePass(first, count, false);
        });
#pragma omp critical(sphStepMoved)
        moved2 = std::max(moved2, mine);
#pragma omp barrier // every thread's displacement; the wall pressure and the count read sources
        if (!searchCertain && !movedTooFar(moved2)) preparePasses(); // the same decision on every thread
    }
    if (searchCertain || movedTooFar(moved2)) {
        rebuildNeighbours();
#pragma omp parallel if (parallel)
        {
            sourceBalance_.share(nf, [&](std::size_t first, std::size_t count) { sourcePass(first, count, true); });
#pragma omp barrier
            preparePasses();
        }
    }
    correct();
    if (halo_) fillHaloOperators();

    // With shifting, the state is final only after shift(): the atEnd work follows it.
    StepEndWork* inPass = shiftingActive() ? nullptr : atEnd;
    Real vmax2 = 0.0, amax2 = 0.0;
#pragma omp parallel if (parallel)
    {
        if (!surface_) {
            // The kick of the particles just accelerated, on the same block: it writes their
            // velocity and vNew_, which the momentum pass does not read.
            momentumBalance_.share(nt_, [&](std::size_t first, std::size_t count) {
                momentum(first, count);
                kickPass(first, count, dt);
            });
            finishPasses(half, inPass, vmax2, amax2);
        } else {
            momentumBalance_.share(nt_, [&](std::size_t first, std::size_t count) { momentum(first, count); });
        }
    }
    if (surface_) {
        addSurfaceForce();
#pragma omp parallel if (parallel)
        {
            kickBalance_.share(nt_, [&](std::size_t first, std::size_t count) { kickPass(first, count, dt); });
            finishPasses(half, inPass, vmax2, amax2);
        }
    }
    if (shiftingActive()) {
        shift(dt, std::sqrt(vmax2));
        if (atEnd) {
            atEnd->begin();
#pragma omp parallel if (parallel)
            endWorkBalance_.share(nt_, [&](std::size_t first, std::size_t count) { atEnd->block(first, count); });
        }
    }
    updateBalances();
    s_.time += dt;
    s_.dt = dt;
    ++s_.step;
    maxima_ = {s_.step, vmax2, amax2};
}

template <int Dim>
void WcsphSolver<Dim>::finishPasses(Real half, StepEndWork* atEnd, Real& vmax2, Real& amax2)
{
    // Every thread of step()'s second region, after the kick. The continuity pass reads the
    // neighbours' new velocities: a barrier, which the end of the single construct running the
    // atEnd work's begin() provides. A halo's new velocities come from their owners once every
    // thread has kicked its particles.
    if (halo_) {
#pragma omp barrier
#pragma omp master
        fillHaloRates(true);
    }
    if (atEnd) {
#pragma omp single
        atEnd->begin();
    } else {
#pragma omp barrier
    }
    // The second half-drift, the pressures and the atEnd work of the particles whose density
    // rates the continuity pass has just computed, on the same block: they write the fluid's
    // fields, which the continuity pass does not read (it reads the source arrays).
    Real v2 = 0.0, a2 = 0.0;
    continuityBalance_.share(nt_, [&](std::size_t first, std::size_t count) {
        continuity(first, count, vNew_.data());
        endPass(first, count, half, v2, a2);
        if (atEnd) atEnd->block(first, count);
    });
#pragma omp critical(sphStepMaxima)
    {
        vmax2 = std::max(vmax2, v2);
        amax2 = std::max(amax2, a2);
    }
}

template <int Dim>
Real WcsphSolver<Dim>::driftPass(std::size_t first, std::size_t count, Real half, bool measure)
{
    // x += dt/2 v, rho += dt/2 drho; returns the block's largest squared displacement since the
    // search if `measure` (else 0).
    auto& f = s_.fluid;
    const auto& drho = *densityRate_;
    const Periodicity<Dim>& periodic = s_.periodic;
    Real m2 = 0.0;
    for (std::size_t k = first; k < first + count; ++k) {
        f.position[k] += half * f.velocity[k];
        f.density[k] += half * drho[k];
        if (measure) m2 = std::max(m2, periodic.minimumImage(f.position[k] - xSearched_[k]).squaredNorm());
    }
    return m2;
}

template <int Dim>
void WcsphSolver<Dim>::kickPass(std::size_t first, std::size_t count, Real dt)
{
    // v += dt a, also into vNew_, the velocities that the continuity pass reads (v_ keeps the
    // old ones, which other threads' momentum passes may still read; the walls' part is zero).
    auto& f = s_.fluid;
    const auto& a = *acceleration_;
    for (std::size_t k = first; k < first + count; ++k) {
        f.velocity[k] += dt * a[k];
        vNew_[k] = f.velocity[k];
    }
}

template <int Dim>
void WcsphSolver<Dim>::endPass(std::size_t first, std::size_t count, Real half, Real& v2, Real& a2)
{
    // The second half-drift, the end pressures (one batched call of the equation of state) and
    // the block's maxima of |v|^2 and |a|^2 (into v2, a2).
    auto& f = s_.fluid;
    const auto& drho = *densityRate_;
    const auto& a = *acceleration_;
    const Periodicity<Dim>& periodic = s_.periodic;
    const bool wrap = periodic.any();
    for (std::size_t k = first; k < first + count; ++k) {
        f.density[k] += half * drho[k];
        f.position[k] += half * f.velocity[k];
        if (wrap) f.position[k] = periodic.wrap(f.position[k]); // output inside the box
        v2 = std::max(v2, f.velocity[k].squaredNorm());
        a2 = std::max(a2, a[k].squaredNorm());
    }
    eos_->pressures(count, f.density.data() + first, f.pressure.data() + first);
}

template <int Dim>
void WcsphSolver<Dim>::evaluateRates()
{
    // Once a run: the passes of step() in regions of their own, without the drifts and the kick.
    lookUpFields();
    const std::size_t nf = s_.fluid.size();
    const bool parallel = Index(nf) >= parallelThreshold;
    const bool searched = needsRebuild();
    if (searched) rebuildNeighbours();
    beginPrepare();
#pragma omp parallel if (parallel)
    {
        sourceBalance_.share(nf, [&](std::size_t first, std::size_t count) { sourcePass(first, count, searched); });
#pragma omp barrier
        preparePasses();
    }
    correct();
    if (halo_) fillHaloOperators();
#pragma omp parallel if (parallel)
    momentumBalance_.share(nt_, [&](std::size_t first, std::size_t count) { momentum(first, count); });
    if (surface_) addSurfaceForce();
    if (halo_) fillHaloRates(false); // (the continuity pass reads the velocities of the state)
#pragma omp parallel if (parallel)
    continuityBalance_.share(nt_, [&](std::size_t first, std::size_t count) { continuity(first, count, v_.data()); });
    // The first step's drift moves the halo with its owners' density rates (later ones come with
    // the caller's refresh of the halo).
    if (halo_) halo_->fillFluid({{densityRate_->data(), sizeof(Real)}});
    updateBalances();
    fluidPressures();
}

template <int Dim>
void WcsphSolver<Dim>::lookUpFields()
{
    // The lookup may insert or resize a field: one thread, before the regions.
    auto& f = s_.fluid;
    acceleration_ = &f.vector("acceleration");
    densityRate_ = &f.scalar("densityRate");
    kernelSum_ = &f.scalar("kernelSum");
    neighbourCount_ = &f.integer("neighbours");
    nt_ = halo_ ? halo_->ownedFluid() : f.size();
    ntw_ = halo_ ? halo_->ownedWall() : s_.wall.size();
}

template <int Dim>
void WcsphSolver<Dim>::updateBalances()
{
    // After a step's regions, each split moves by its timings (a no-op for a pass that did not
    // run on a team since the last update).
    for (ThreadBalance* b : {&driftBalance_, &sourceBalance_, &wallBalance_, &countBalance_, &fillBalance_,
                             &momentumBalance_, &kickBalance_, &continuityBalance_, &endWorkBalance_}) {
        b->update();
    }
}

template <int Dim>
void WcsphSolver<Dim>::beginPrepare()
{
    // One thread: the sizes of the source arrays (wallPressurePass fills the walls' part; a
    // search has copied the positions) and of the pair list's offsets.
    auto& f = s_.fluid;
    const std::size_t nf = f.size(), nw = s_.wall.size(), n = nf + nw;
    rho_.resize(n);
    p_.resize(n);
    m_.resize(n);
    vol_.resize(n);
    pOverRho2_.resize(n);
    v_.resize(n);
    vNew_.resize(n);
    // The corrected divergence reads the walls' tangential fluid velocity (wallSource).
    if (usesWallSlip()) wallSlip_.resize(nw);
    else wallSlip_.clear();
    corrected_ = correction_->usesMatrices()
                 && (settings_.correctDivergence || settings_.correctDensityGradient || settings_.correctPressureGradient);
    secondMoments_ = corrected_ && correction_->usesSecondMoments();
    if (densityGradientTerm()) gradRho_.resize(nf);
    const bool recompute = settings_.pairData == WcsphSettings::PairStorage::Recomputed
                           || (settings_.pairData == WcsphSettings::PairStorage::Auto && autoRecompute_ && canRecompute());
    if (recompute && !recompute_) {
        // The stored arrays' memory goes back to the system.
        fluidList_ = NeighbourList{};
        pairs_ = PairData<Dim>{};
    }
    recompute_ = recompute;
    pairs_.momentsOnly = recompute_;
    if (!recompute_) {
        fluidList_.offsets.resize(nt_ + 1);
        fluidList_.offsets[0] = 0;
        pairs_.x.resize(nt_);
    }
}

template <int Dim>
void WcsphSolver<Dim>::preparePasses()
{
    // Every thread of a region, after the source arrays and a barrier: the wall pressure, then
    // this step's pairs (the candidates of the Verlet list within the kernel radius: a count
    // pass, a prefix sum, a fill pass), with their geometry, volumes and kernel values.
    if (s_.wall.size() > 0) {
        wallBalance_.share(pairBlocks(wallList_.offsets),
                           [&](std::size_t first, std::size_t count) { wallPressurePass(first, count); });
    }
    if (recompute_) {
        // No pair list to size: each target's pairs come from the Verlet list in every pass.
#pragma omp barrier // the walls' sources for the fill's volumes
        // (A halo's walls from their owners, on the master thread: the single's barrier follows.)
        if (halo_) {
#pragma omp master
            fillHaloWalls();
        }
#pragma omp single
        sizePairs();
        fillBalance_.share(nt_, [&](std::size_t first, std::size_t count) { fillTargets(first, count); });
        return;
    }
    // (No barrier: the count reads only the positions.)
    countBalance_.share(nt_, [&](std::size_t first, std::size_t count) { countPairsPass(first, count); });
#pragma omp barrier // every target's count, and the walls' sources for the fill's volumes
    if (halo_) {
#pragma omp master
        fillHaloWalls();
    }
#pragma omp single
    sizePairs();
    fillBalance_.share(pairBlocks(fluidList_.offsets),
                       [&](std::size_t first, std::size_t count) { fillPairsPass(first, count); });
}

template <int Dim>
void WcsphSolver<Dim>::sourcePass(std::size_t first, std::size_t count, bool searched)
{
    // The fluid's pressures and its part of the source arrays.
    auto& f = s_.fluid;
    eos_->pressures(count, f.density.data() + first, f.pressure.data() + first);
    for (std::size_t k = first; k < first + count; ++k) {
        if (!searched) x_[k] = f.position[k];
        rho_[k] = f.density[k];
        p_[k] = f.pressure[k];
        m_[k] = f.mass[k];
        vol_[k] = m_[k] / rho_[k];
        pOverRho2_[k] = p_[k] / (rho_[k] * rho_[k]);
        v_[k] = f.velocity[k];
    }
}

template <int Dim>
void WcsphSolver<Dim>::correct()
{
    // One thread (the correction's loop is a region of its own): the correction's operators or
    // weights from this step's pairs, and the fallback levels.
    auto& level = s_.fluid.integer("fallbackLevel");
    if (corrected_) {
        // The compact operators when the model has them (no per-pair weights to store and read),
        // else the weights (discontinuity-aware models, plugins).
        // (Recomputing, the fill has built the operators already.)
        operators_ = recompute_ || correction_->computeOperators(pairs_, ops_);
        if (!operators_) correction_->compute(pairs_, weights_);
        if (operators_ && settings_.plainBelowLambda > 0) plainAtFreeSurface();
        momentSums_ = operators_ && ops_.usesMomentSums();
        if (!operators_ && settings_.form != WcsphSettings::Form::NonConservative) buildReversePairs();
        const std::vector<int>& l = operators_ ? ops_.level : weights_.level;
        std::copy(l.begin(), l.end(), level.begin());
    } else {
        std::fill(level.begin(), level.end(), 0);
    }
}

template <int Dim>
bool WcsphSolver<Dim>::searchRequired() const
{
    // After an output (requestNeighbourRebuild), at the start, or with another particle count.
    const std::size_t nf = s_.fluid.size();
    return rebuild_ || xSearched_.size() != nf || x_.size() != nf + s_.wall.size();
}

template <int Dim>
bool WcsphSolver<Dim>::movedTooFar(Real moved2) const
{
    // A pair can have come closer than the radius only if a particle moved more than skin / 2
    // (fluid-fluid) or skin (fluid-wall; walls are fixed) since the search.
    return 4.0 * moved2 >= skin_ * skin_;
}

template <int Dim>
bool WcsphSolver<Dim>::needsRebuild() const
{
    // evaluateRates()'s test, which measures the displacement itself (step()'s drift does).
    if (searchRequired()) return true;
    const auto& x = s_.fluid.position;
    Real moved2 = 0.0;
    const Index nf = Index(x.size());
#pragma omp parallel for reduction(max : moved2) schedule(static) if (nf >= parallelThreshold)
    for (Index i = 0; i < nf; ++i) {
        moved2 = std::max(moved2, s_.periodic.minimumImage(x[std::size_t(i)] - xSearched_[std::size_t(i)]).squaredNorm());
    }
    return movedTooFar(moved2);
}

template <int Dim>
void WcsphSolver<Dim>::rebuildNeighbours()
{
    // Fluid targets against fluid and wall sources; wall targets (for the wall pressure) against
    // the same grid, keeping fluid sources only. Sorting by cell keeps the pair loops' memory
    // access local; the order only changes here.
    auto& f = s_.fluid;
    auto& w = s_.wall;
    const std::size_t nf = f.size(), nw = w.size();
    const Real reach = radius_ + skin_;
    // Particles move less than a skin between searches, so the cell order stays good for many
    // of them: re-sort (a serial permutation of every field) at the searches after an output and
    // at every sortEvery-th search in between. The schedule counts from the last output, so a
    // restart from an output sorts at the same steps as the uninterrupted run.
    constexpr int sortEvery = 8;
    if (keepOrder_) {
        // The order belongs to the caller (a parallel run's owned particles, then its halo).
    } else if (rebuild_ || ++searchesSinceSort_ >= sortEvery) {
        sortByCell(f, reach);
        searchesSinceSort_ = 0;
    }
    x_.resize(nf + nw);
    xSearched_.resize(nf);
    const Index n = Index(nf + nw);
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) {
        const std::size_t k = std::size_t(i);
        if (k < nf) x_[k] = xSearched_[k] = f.position[k];
        else x_[k] = w.position[k - nf];
    }
    grid_.build(x_, reach, s_.periodic);
    // Targets: the owned particles (a halo's are sources only).
    auto owned = [](const std::vector<Vec<Dim>>& x, std::size_t n) {
        return std::vector<Vec<Dim>>(x.begin(), x.begin() + std::ptrdiff_t(n));
    };
    findNeighbours(grid_, x_, nt_ == nf ? f.position : owned(f.position, nt_), reach, verletFluid_);
    // The walls' fluid sources only (the fluid comes first in the source arrays).
    if (ntw_ > 0) findNeighbours(grid_, x_, ntw_ == nw ? w.position : owned(w.position, ntw_), reach, wallList_, nf);
    else wallList_ = NeighbourList{};
    rebuild_ = false;
    ++rebuilds_;
}

template <int Dim>
bool WcsphSolver<Dim>::densityGradientTerm() const
{
    return settings_.diffusion == WcsphSettings::Diffusion::DeltaSph && settings_.delta > 0;
}

template <int Dim>
void WcsphSolver<Dim>::momentum(std::size_t first, std::size_t count)
{
    const bool gravity = s_.gravity.squaredNorm() > 0;
    const bool walls = s_.wall.size() > 0;
    dispatchBool(settings_.alpha > 0 || settings_.viscosity == WcsphSettings::Viscosity::Riemann, [&](auto A) {
        dispatchBool(settings_.mu > 0, [&](auto L) {
            dispatchBool(walls, [&](auto Wl) {
                dispatchBool(gravity, [&](auto G) {
                    dispatchGradient(gradientMode(settings_.correctDensityGradient), [&](auto C) {
                        dispatchBool(densityGradientTerm(), [&](auto D) {
                            dispatchGradient(gradientMode(settings_.correctPressureGradient), [&](auto P) {
                                momentumPass<decltype(A)::value, decltype(L)::value, decltype(Wl)::value,
                                             decltype(G)::value, decltype(C)::value, decltype(D)::value,
                                             decltype(P)::value>(first, count);
                            });
                        });
                    });
                });
            });
        });
    });
}

template <int Dim>
void WcsphSolver<Dim>::addSurfaceForce()
{
    surface_->addAcceleration(s_, pairs_, corrected_ && !operators_ ? &weights_ : nullptr, *acceleration_);
}

template <int Dim>
void WcsphSolver<Dim>::continuity(std::size_t first, std::size_t count, const Vec<Dim>* v)
{
    const bool diffusion = settings_.diffusion == WcsphSettings::Diffusion::Riemann ||
                           (settings_.diffusion != WcsphSettings::Diffusion::None && settings_.delta > 0);
    const bool walls = s_.wall.size() > 0;
    dispatchBool(diffusion, [&](auto D) {
        dispatchBool(walls, [&](auto Wl) {
            dispatchGradient(gradientMode(settings_.correctDivergence), [&](auto C) {
                continuityPass<decltype(D)::value, decltype(Wl)::value, decltype(C)::value>(first, count, v);
            });
        });
    });
}

template <int Dim>
void WcsphSolver<Dim>::wallPressurePass(std::size_t firstBlock, std::size_t blocks)
{
    // Adami, Hu & Adams (2012) eq. 27 with fixed walls (a_w = 0):
    //   p_w = (sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf,
    // rho_w from the inverse equation of state; no-slip velocity -sum_f v_f W_wf / sum_f W_wf.
    const auto& w = s_.wall;
    const Vec<Dim> g = s_.gravity;
    // Distances, kernel and sums a block of wall targets at a time (one batched kernel call per
    // block), as in fillPairsPass.
    forPairBlocks(wallList_.offsets, firstBlock, blocks,
                  [&](std::size_t i0, std::size_t i1, std::size_t k0, std::size_t k1, std::vector<Real>& r,
                      std::vector<Real>& W) {
        for (std::size_t iw = i0; iw < i1; ++iw) {
            const Vec<Dim> xw = w.position[iw];
            for (Index k = wallList_.offsets[iw]; k < wallList_.offsets[iw + 1]; ++k) {
                const std::size_t j = std::size_t(wallList_.neighbours[std::size_t(k)]);
                // Fluid sources only; candidates beyond the radius (the skin) get W = 0.
                r[std::size_t(k) - k0] = image(xw - x_[j]).norm();
            }
        }
        kernel_->evaluateUniform(k1 - k0, r.data(), h_, W.data(), nullptr);
        for (std::size_t iw = i0; iw < i1; ++iw) wallSource(iw, g, W.data(), k0);
    });
}

// Wall particle iw's pressure, density and velocity from its fluid neighbours; pairW[k - first]
// is the kernel value of pair k of wallList_.
template <int Dim>
inline void WcsphSolver<Dim>::wallSource(std::size_t iw, const Vec<Dim>& g, const Real* pairW, std::size_t first)
{
    auto& w = s_.wall;
    const std::size_t nf = s_.fluid.size();
    const Vec<Dim> xw = w.position[iw];
    Real sumW = 0.0, sumP = 0.0;
    Vec<Dim> sumRhoX = Vec<Dim>::Zero(); // sum_f rho_f (x_w - x_f) W_wf: points into the wall
    Vec<Dim> sumV = Vec<Dim>::Zero();
    for (Index k = wallList_.offsets[iw]; k < wallList_.offsets[iw + 1]; ++k) {
        const std::size_t j = std::size_t(wallList_.neighbours[std::size_t(k)]);
        const Real W = pairW[std::size_t(k) - first];
        sumW += W;
        sumP += p_[j] * W;
        sumRhoX += (rho_[j] * W) * image(xw - x_[j]);
        sumV += W * v_[j];
    }
    Real pw = 0.0;
    Vec<Dim> vw = Vec<Dim>::Zero();
    if (sumW > 0) {
        pw = (sumP + g.dot(sumRhoX)) / sumW;
        vw = -sumV / sumW;
    }
    // Walls push but do not pull: a negative extrapolated pressure (a splash leaving the
    // wall) is set to the background pressure, which avoids fluid sticking to walls.
    pw = std::max(pw, eos_->backgroundPressure());
    const Real rw = eos_->density(pw);
    w.pressure[iw] = pw;
    w.density[iw] = rw;
    w.velocity[iw] = vw;
    if (!wallSlip_.empty()) {
        // The corrected divergence's wall velocity: the tangential part of the fluid's mean
        // velocity (normal from the wall towards its fluid), the wall's own (zero) normal part.
        // A corrected divergence is exact for linear fields, so with the walls at rest (v = 0) it
        // would read the no-slip jump beside a fast flow as a velocity gradient along the wall:
        // at a surge front running along the bottom, a compression that reached 1.36 rho0 at
        // t = 0.4 s in the dam break (dx 0.02). This keeps only the normal (no-penetration) part.
        // (A mirror, reversing the normal part, doubled the expansion where the column leaves the
        // left wall: 0.65 rho0 at t = 0.19 s.)
        const Vec<Dim> mean = -vw;
        const Real len = sumRhoX.norm();
        const Vec<Dim> n = len > 0 ? Vec<Dim>(-sumRhoX / len) : Vec<Dim>::Zero();
        wallSlip_[iw] = mean - mean.dot(n) * n;
    }
    wallSourceArrays(nf, iw);
}

// The source arrays' entries of wall particle iw (after the fluid's nf) from its pressure and
// density.
template <int Dim>
inline void WcsphSolver<Dim>::wallSourceArrays(std::size_t nf, std::size_t iw)
{
    const auto& w = s_.wall;
    const Real pw = w.pressure[iw], rw = w.density[iw];
    rho_[nf + iw] = rw;
    p_[nf + iw] = pw;
    m_[nf + iw] = w.mass[iw];
    vol_[nf + iw] = m_[nf + iw] / rw;
    pOverRho2_[nf + iw] = pw / (rw * rw);
    v_[nf + iw] = Vec<Dim>::Zero(); // walls are fixed: continuity sees their true velocity
    vNew_[nf + iw] = Vec<Dim>::Zero();
}

template <int Dim>
void WcsphSolver<Dim>::fillHaloWalls()
{
    // The owners' wall pressures, densities and no-slip velocities (and the tangential
    // velocities where they are read); the halo walls' source entries follow as wallSource
    // makes them. Walls are never targets here, so a process without walls exchanges too.
    auto& w = s_.wall;
    std::vector<SolverHalo::Array> arrays{{w.pressure.data(), sizeof(Real)},
                                          {w.density.data(), sizeof(Real)},
                                          {w.velocity.data(), sizeof(Vec<Dim>)}};
    if (usesWallSlip()) arrays.push_back({wallSlip_.data(), sizeof(Vec<Dim>)});
    halo_->fillWall(arrays);
    const std::size_t nf = s_.fluid.size();
    for (std::size_t iw = ntw_; iw < w.size(); ++iw) wallSourceArrays(nf, iw);
}

template <int Dim>
void WcsphSolver<Dim>::fillHaloOperators()
{
    // The operators of the halo's particles where a pair reads b_ji (they are built for targets
    // only), and the viscosity's scales. The decision rests on the settings alone: the same on
    // every process.
    std::vector<SolverHalo::Array> arrays;
    if (corrected_ && needsNeighbourOperators()) {
        ops_.G.resize(s_.fluid.size());
        arrays.push_back({ops_.G.data(), sizeof(typename GradientOperators<Dim>::Matrix)});
    }
    if (viscosityRenormalised()) arrays.push_back({viscousScale_.data(), sizeof(Real)});
    if (!arrays.empty()) halo_->fillFluid(arrays);
}

template <int Dim>
void WcsphSolver<Dim>::fillHaloRates(bool kicked)
{
    // What the continuity pass reads of a neighbour: its new velocity and delta-SPH's density
    // gradient.
    std::vector<SolverHalo::Array> arrays;
    if (kicked) arrays.push_back({vNew_.data(), sizeof(Vec<Dim>)});
    if (densityGradientTerm()) arrays.push_back({gradRho_.data(), sizeof(Vec<Dim>)});
    if (!arrays.empty()) halo_->fillFluid(arrays);
}

template <int Dim>
void WcsphSolver<Dim>::countPairsPass(std::size_t first, std::size_t count)
{
    // Each target's candidates within the kernel radius (offsets[i + 1]; sizePairs sums them).
    const Real radius2 = radius_ * radius_;
    auto& offsets = fluidList_.offsets;
    for (std::size_t ii = first; ii < first + count; ++ii) {
        const Vec<Dim> xi = x_[ii];
        pairs_.x[ii] = xi; // the targets' positions, for the correction
        Index n = 0;
        for (Index k = verletFluid_.offsets[ii]; k < verletFluid_.offsets[ii + 1]; ++k) {
            n += image(x_[std::size_t(verletFluid_.neighbours[std::size_t(k)])] - xi).squaredNorm() < radius2;
        }
        offsets[ii + 1] = n;
    }
}

template <int Dim>
bool WcsphSolver<Dim>::needsIndicators() const
{
    // Marrone's indicator, once a step, for plainAtFreeSurface and the shifting model.
    return (corrected_ && settings_.plainBelowLambda > 0) || shiftingActive();
}

template <int Dim>
void WcsphSolver<Dim>::sizePairs()
{
    // One thread, between the count and the fill: the prefix sum of the counts (serial, in
    // index order) and the sizes of the pair arrays.
    const std::size_t nf = s_.fluid.size(), nt = nt_;
    if (recompute_) {
        recomputedPairs_ = 0;
    } else {
        pairs_.h.resize(nt, h_);
        auto& offsets = fluidList_.offsets;
        for (std::size_t i = 0; i < nt; ++i) offsets[i + 1] += offsets[i];
        const std::size_t np = std::size_t(offsets[nt]);
        fluidList_.neighbours.resize(np);
        pairs_.list = &fluidList_;
        pairs_.self.resize(nt);
        pairs_.dx.resize(np);
        pairs_.W.resize(np);
        pairs_.V.resize(np);
        pairs_.gradW.resize(np);
    }
    // The moment sums for a matrix correction, and for shifting's free-surface test (stored);
    // recomputing, the fill builds the operators from each block's sums.
    if (!recompute_ && (corrected_ || shiftingActive())) pairs_.moments.resize(nt);
    else pairs_.moments.clear();
    if (recompute_ && corrected_) ops_.resize(nt);
    if (needsIndicators()) indicator_.resize(nt);
    else indicator_.clear();
    if (viscosityRenormalised()) viscousScale_.resize(nf); // a halo's from their owners
    else viscousScale_.clear();
}

template <int Dim>
void WcsphSolver<Dim>::fillPairsPass(std::size_t firstBlock, std::size_t blocks)
{
    // grad_i W_ij = W'(r) (x_i - x_j) / r = -W'(r) d_ij / r; with it the kernel sum
    // sum_j W_ij V_j (about 1 in the bulk, about 0.5 at a free surface, small for splash
    // particles: field `kernelSum`) and the neighbour count (field `neighbours`, self and walls
    // included) that the density guard uses to tell splashes from the bulk.
    // With a matrix correction, also the per-target sums its matrices are built from
    // (PairMoments), while the pair data is in cache, instead of a second pass in the correction,
    // and from them Marrone's free-surface indicator where it is needed.
    // The fill, the kernel and the sums a block of targets at a time: one batched kernel call
    // per block, and the block's pairs are still in cache for the sums. (As three regions of
    // their own they cost two more fork/joins a step, and the pair arrays went through memory
    // three times.) The distances and W' live only as long as their block.
    // (Writing straight into the pair arrays, with a branch on the distance: gathering each
    // target's candidates without one first, as pairsOf does, was 10% slower on 2 threads, where
    // this pass waits on memory.)
    const Real radius2 = radius_ * radius_;
    const auto& offsets = fluidList_.offsets;
    forPairBlocks(offsets, firstBlock, blocks,
                  [&](std::size_t i0, std::size_t i1, std::size_t k0, std::size_t k1, std::vector<Real>& r,
                      std::vector<Real>& dWdr) {
        for (std::size_t ii = i0; ii < i1; ++ii) {
            const Vec<Dim> xi = x_[ii];
            pairs_.self[ii] = -1;
            std::size_t kk = std::size_t(offsets[ii]);
            for (Index c = verletFluid_.offsets[ii]; c < verletFluid_.offsets[ii + 1]; ++c) {
                const std::int32_t jj = verletFluid_.neighbours[std::size_t(c)];
                const std::size_t j = std::size_t(jj);
                const Vec<Dim> d = image(x_[j] - xi);
                const Real r2 = d.squaredNorm();
                if (!(r2 < radius2)) continue;
                fluidList_.neighbours[kk] = jj;
                pairs_.dx[kk] = d;
                pairs_.V[kk] = vol_[j];
                r[kk - k0] = std::sqrt(r2);
                if (j == ii) pairs_.self[ii] = Index(kk);
                ++kk;
            }
        }
        kernel_->evaluateUniform(k1 - k0, r.data(), h_, pairs_.W.data() + k0, dWdr.data());
        for (std::size_t kk = k0; kk < k1; ++kk) {
            const Real rk = r[kk - k0];
            pairs_.gradW[kk] = rk > 0 ? Vec<Dim>((-dWdr[kk - k0] / rk) * pairs_.dx[kk]) : Vec<Dim>::Zero();
        }
        PairMoments<Dim>* const moments = pairs_.moments.empty() ? nullptr : pairs_.moments.data();
        for (std::size_t ii = i0; ii < i1; ++ii) targetSums(ii, storedPairs(ii), moments ? moments + ii : nullptr);
    });
}

template <int Dim>
void WcsphSolver<Dim>::fillTargets(std::size_t first, std::size_t count)
{
    // fillPairsPass's sums with pairData recomputed: each target's pairs from pairsOf, and the
    // correction's operators a block of pairBlock targets at a time from the block's moments,
    // which live only as long as the block (208 bytes a particle in 3D, stored).
    PairScratch scratch;
    PairData<Dim> block;
    block.momentsOnly = true;
    GradientOperators<Dim> blockOps;
    std::size_t pairs = 0, fallbacks = 0;
    for (std::size_t b0 = first; b0 < first + count; b0 += std::size_t(pairBlock)) {
        const std::size_t n = std::min(std::size_t(pairBlock), first + count - b0);
        block.moments.resize(n);
        block.h.assign(n, h_);
        for (std::size_t q = 0; q < n; ++q) {
            const TargetPairs tp = pairsOf(b0 + q, scratch);
            targetSums(b0 + q, tp, corrected_ ? &block.moments[q] : nullptr);
            pairs += tp.count;
        }
        if (!corrected_) continue;
        correction_->computeOperators(block, blockOps);
        std::copy(blockOps.G.begin(), blockOps.G.end(), ops_.G.begin() + std::ptrdiff_t(b0));
        std::copy(blockOps.level.begin(), blockOps.level.end(), ops_.level.begin() + std::ptrdiff_t(b0));
        fallbacks += blockOps.fallbacks;
    }
#pragma omp atomic
    recomputedPairs_ += pairs;
#pragma omp atomic
    ops_.fallbacks += fallbacks;
}

// The views of target i's pairs (see TargetPairs): the stored arrays ...
template <int Dim>
inline typename WcsphSolver<Dim>::TargetPairs WcsphSolver<Dim>::storedPairs(std::size_t i) const
{
    const std::size_t k0 = std::size_t(fluidList_.offsets[i]), k1 = std::size_t(fluidList_.offsets[i + 1]);
    return {k0, k1 - k0, fluidList_.neighbours.data() + k0, pairs_.dx.data() + k0, pairs_.W.data() + k0,
            pairs_.V.data() + k0, pairs_.gradW.data() + k0};
}

// Target i's Verlet candidates within the kernel radius, in their order: sources into s.j, d_ij
// into s.dx, r^2 into s.r; returns their count.
template <int Dim>
inline std::size_t WcsphSolver<Dim>::candidatesWithin(std::size_t i, PairScratch& s) const
{
    const Real radius2 = radius_ * radius_;
    const Index c0 = verletFluid_.offsets[i], c1 = verletFluid_.offsets[i + 1];
    const std::size_t candidates = std::size_t(c1 - c0);
    if (s.j.size() < candidates) {
        s.j.resize(candidates);
        s.dx.resize(candidates);
        s.gradW.resize(candidates);
        s.r.resize(candidates);
        s.W.resize(candidates);
        s.dWdr.resize(candidates);
        s.V.resize(candidates);
    }
    const Vec<Dim> xi = x_[i];
    const std::int32_t* const candidate = verletFluid_.neighbours.data();
    const Vec<Dim>* const x = x_.data();
    std::size_t n = 0;
    for (Index c = c0; c < c1; ++c) {
        // Written whether or not the pair is in: no branch to mispredict on the distance (a
        // tenth of the candidates are out, at random).
        const std::int32_t jj = candidate[std::size_t(c)];
        const Vec<Dim> d = image(x[std::size_t(jj)] - xi);
        const Real r2 = d.squaredNorm();
        s.j[n] = jj;
        s.dx[n] = d;
        s.r[n] = r2;
        n += r2 < radius2 ? 1 : 0;
    }
    return n;
}

// ... or, recomputing, the candidates within the kernel radius with the same arithmetic as
// fillPairsPass (the same pairs in the same order, bit for bit the same numbers).
template <int Dim>
inline typename WcsphSolver<Dim>::TargetPairs WcsphSolver<Dim>::pairsOf(std::size_t i, PairScratch& s) const
{
    if (!recompute_) return storedPairs(i);
    const std::size_t n = candidatesWithin(i, s);
    // Loops of one operation each, which vectorise (the square roots and divisions dominate).
    Real* const r = s.r.data();
    Real* const dWdr = s.dWdr.data();
    for (std::size_t q = 0; q < n; ++q) r[q] = std::sqrt(r[q]);
    for (std::size_t q = 0; q < n; ++q) s.V[q] = vol_[std::size_t(s.j[q])];
    kernel_->evaluateUniform(n, r, h_, s.W.data(), dWdr);
    for (std::size_t q = 0; q < n; ++q) dWdr[q] = r[q] > 0 ? -dWdr[q] / r[q] : 0.0; // grad W = this d
    for (std::size_t q = 0; q < n; ++q) s.gradW[q] = dWdr[q] * s.dx[q];
    return {0, n, s.j.data(), s.dx.data(), s.W.data(), s.V.data(), s.gradW.data()};
}

template <int Dim>
void WcsphSolver<Dim>::targetSums(std::size_t ii, const TargetPairs& tp, PairMoments<Dim>* out)
{
    // The kernel sum, the neighbour count, the viscosity's scale, the moments (into *out, if
    // given; KGF's second moment only where the correction reads it) and the indicator of
    // target ii (see fillPairsPass).
    Real sum = 0.0;
    PairMoments<Dim> m;
    const bool moments = out != nullptr;
    if (moments && secondMoments_) {
        for (std::size_t q = 0; q < tp.count; ++q) {
            sum += tp.W[q] * tp.V[q];
            m.template add<true>(tp.W[q], tp.V[q], tp.gradW[q], tp.dx[q]);
        }
    } else if (moments) {
        for (std::size_t q = 0; q < tp.count; ++q) {
            sum += tp.W[q] * tp.V[q];
            m.template add<false>(tp.W[q], tp.V[q], tp.gradW[q], tp.dx[q]);
        }
    } else {
        for (std::size_t q = 0; q < tp.count; ++q) sum += tp.W[q] * tp.V[q];
    }
    (*kernelSum_)[ii] = sum;
    (*neighbourCount_)[ii] = int(tp.count);
    if (!viscousScale_.empty()) {
        // Dim / sum_j V_j d_ij . grad_i W_ij: 1 for the continuous kernel.
        Real trace = 0.0;
        for (std::size_t q = 0; q < tp.count; ++q) trace += tp.V[q] * tp.gradW[q].dot(tp.dx[q]);
        viscousScale_[ii] = trace > 0 ? Real(Dim) / trace : 1.0;
    }
    if (!moments) return;
    *out = m;
    // From the stored copy: passing m itself would take its address, which kept it out of
    // registers in the pair loop above (20% more instructions in this pass).
    if (!indicator_.empty()) indicator_[ii] = freeSurfaceIndicator(*out);
}

template <int Dim>
void WcsphSolver<Dim>::plainAtFreeSurface()
{
    // Particles on the free surface (Marrone's indicator below plainBelowLambda) take plain
    // SPH's operator, sum_j V_j grad W_ij (f_j - f_i): a corrected divergence there reads the
    // one-sided support of a thinning sheet as expansion (densities below the guard band in the
    // run-up). The conservative forms stay conservative with any mix of operators.
    const Real threshold = settings_.plainBelowLambda;
    inThreadBlocks(nt_, parallelThreshold, [&](std::size_t first, std::size_t count) {
        for (std::size_t i = first; i < first + count; ++i) {
            if (!(indicator_[i] < threshold)) continue;
            local::sphWeights(pairs_, i, AllPairs{}, ops_);
            ops_.level[i] = 2;
        }
    });
}

template <int Dim>
void WcsphSolver<Dim>::buildReversePairs()
{
    // reverse_[k] is the pair (j, i) of pair k = (i, j) between fluid particles (rows ascending);
    // wall sources have none (-1).
    const auto& list = fluidList_;
    const std::size_t nf = s_.fluid.size();
    reverse_.resize(list.pairs());
    const Index nfi = Index(nf);
#pragma omp parallel for schedule(static) if (nfi >= parallelThreshold)
    for (Index i = 0; i < nfi; ++i) {
        for (Index k = list.offsets[std::size_t(i)]; k < list.offsets[std::size_t(i) + 1]; ++k) {
            const std::size_t j = std::size_t(list.neighbours[std::size_t(k)]);
            if (j >= nf) {
                reverse_[std::size_t(k)] = -1;
                continue;
            }
            const std::int32_t* first = list.begin(j);
            const std::int32_t* it = std::lower_bound(first, list.end(j), std::int32_t(i));
            reverse_[std::size_t(k)] = list.offsets[j] + Index(it - first);
        }
    }
}

// b_ji, the gradient weight of the reverse pair (target j, source i) of pair k = (i, j), j fluid:
// from j's operator and the pair terms seen from j (grad_j W_ji = -grad_i W_ij, d_ji = -d_ij).
template <int Dim>
inline Vec<Dim> WcsphSolver<Dim>::reverseWeight(const TargetPairs& tp, std::size_t q, std::size_t i,
                                                std::size_t j) const
{
    if (operators_) {
        const Real Vi = m_[i] / rho_[i];
        return ops_.G[j] * GradientOperators<Dim>::terms(tp.W[q], Vi, -tp.gradW[q], -tp.dx[q]);
    }
    return weights_.b[std::size_t(reverse_[tp.first + q])];
}

template <int Dim>
void WcsphSolver<Dim>::shift(Real dt, Real maxSpeed)
{
    // From the step's (mid-point) pairs; the next step's drift sees the displacement, so the
    // Verlet list stays valid.
    auto& f = s_.fluid;
    const ShiftingInput<Dim> in{pairs_, *kernel_, h_, s_.dx, maxSpeed, dt, &indicator_};
    shifting_->compute(in, shiftResult_);
    auto& surface = f.integer("freeSurface");
    const std::size_t nf = f.size();
    const bool wrap = s_.periodic.any();
    inThreadBlocks(nf, parallelThreshold, [&](std::size_t first, std::size_t count) {
        for (std::size_t k = first; k < first + count; ++k) {
            f.position[k] += shiftResult_.shift[k];
            if (wrap) f.position[k] = s_.periodic.wrap(f.position[k]);
            surface[k] = shiftResult_.surface[k];
        }
    });
}

template <int Dim>
int WcsphSolver<Dim>::gradientMode(bool correctedTerm) const
{
    if (!corrected_ || !correctedTerm) return Plain;
    return operators_ ? Operators : PairWeights;
}

// The gradient weight of pair q of a target: the correction's b_k, or plain SPH V_j grad_i W_ij.
template <int Dim>
template <int Grad>
inline Vec<Dim> WcsphSolver<Dim>::gradientWeight(const TargetPairs& tp, std::size_t q) const
{
    if constexpr (Grad == PairWeights) return weights_.b[tp.first + q];
    else return tp.V[q] * tp.gradW[q];
}

template <int Dim>
template <bool Artificial, bool Laminar, bool Walls, bool Gravity, int Grad, bool DensityGradient, int PressureGrad>
void WcsphSolver<Dim>::momentumPass(std::size_t first, std::size_t count)
{
    auto& f = s_.fluid;
    auto& acc = *acceleration_;
    const std::size_t nf = f.size();
    // Raw pointers to the arrays of the pair loop, and each target's TargetPairs: locals, which no
    // store can change, so the compiler keeps them in registers (member vectors are reloaded
    // through `this`).
    const Vec<Dim>* const wallVisc = s_.wall.velocity.data();
    const Real h = h_, eta2 = 0.01 * h_ * h_;
    // The laminar term's guard against r -> 0 only: x.grad W / r^2 = W'(r) / r stays finite for the
    // kernels here. Morris's 0.01 h^2 lowers the viscosity by about 1.5% at h = 2 dx, at every
    // resolution (the Taylor-Green vortex's kinetic energy decayed 2.8% too slowly at t = 1 for
    // dx = 1/50 and 1/100 alike).
    const Real laminarEta2 = 1e-6 * h_ * h_;
    const Real c0 = eos_->c0();
    const bool renormalised = viscosityRenormalised();
    const Real twoMu = 2.0 * settings_.mu;
    const Real alpha = settings_.alpha;
    const bool alphaWalls = settings_.alphaWalls;
    const bool riemann = settings_.viscosity == WcsphSettings::Viscosity::Riemann;
    const Real riemannEta = settings_.eta;
    const Vec<Dim> g = s_.gravity;
    // How the pressure force's gradient is formed, a template parameter as Grad is for the density
    // gradient: the loop carries only that form's sums. (At run time, the unused sums kept the
    // accumulators out of registers: 10% more time in this pass, fpm, dx 0.01, one thread.)
    constexpr bool correctedP = PressureGrad != Plain;
    constexpr bool operatorP = PressureGrad == Operators;
    // The conservative forms (WcsphSolver.hpp): m_i a_i = -sum_j (c_ij V_i b_ij - q_ij V_j b_ji),
    // (c, q) = (p_i, p_j) adjoint, (p_j, p_i) reverse; walls: -(p_i + p_j) V_i b_ij.
    const bool conservativeP = correctedP && settings_.form != WcsphSettings::Form::NonConservative;
    const bool reverseForm = settings_.form == WcsphSettings::Form::Reverse;
    using Ops = GradientOperators<Dim>;
    PairScratch scratch;
    // s += df (W V, V grad W, W V d), the moment part only if an operator reads it.
    const bool moments = momentSums_;
    auto addSums = [moments](typename Ops::Sums& sum, Real df, Real wv, const Vec<Dim>& vgw, const Vec<Dim>& d) {
        sum[0] += df * wv;
        sum.template segment<Dim>(1) += df * vgw;
        if (moments) sum.template tail<Dim>() += (df * wv) * d;
    };

    for (std::size_t ii = first; ii < first + count; ++ii) {
        const Real rhoi = rho_[ii], pi = p_[ii];
        const Real pOverRho2 = pOverRho2_[ii];
        const Vec<Dim> vi = v_[ii];
        Vec<Dim> a = Vec<Dim>::Zero(), gradP = Vec<Dim>::Zero(), gradRho = Vec<Dim>::Zero();
        Vec<Dim> fromNeighbours = Vec<Dim>::Zero(); // conservative forms: sum_j q_ij V_j b_ji
        typename Ops::Sums sumRho = Ops::Sums::Zero(), sumP = Ops::Sums::Zero();
        const TargetPairs tp = pairsOf(ii, scratch);
        for (std::size_t kk = 0; kk < tp.count; ++kk) {
            const std::size_t j = std::size_t(tp.j[kk]);
            if (j == ii) continue;
            const Vec<Dim> gw = tp.gradW[kk];
            const Real rhoj = rho_[j], mj = m_[j];
            // delta-SPH's renormalised density gradient, sum_j B_ij (rho_j - rho_i).
            if constexpr (DensityGradient) {
                if constexpr (Grad == Operators) addSums(sumRho, rhoj - rhoi, tp.W[kk] * tp.V[kk], tp.V[kk] * gw, tp.dx[kk]);
                else gradRho += (rhoj - rhoi) * gradientWeight<Grad>(tp, kk);
            }
            if (conservativeP) {
                const bool wall = Walls && j >= nf;
                const Real c = wall ? pi + p_[j] : reverseForm ? p_[j] : pi;
                if (operatorP) addSums(sumP, c, tp.W[kk] * tp.V[kk], tp.V[kk] * gw, tp.dx[kk]);
                else gradP += c * weights_.b[tp.first + kk];
                if (!wall) fromNeighbours += ((reverseForm ? pi : p_[j]) * tp.V[kk]) * reverseWeight(tp, kk, ii, j);
            } else if (operatorP) addSums(sumP, p_[j] - pi, tp.W[kk] * tp.V[kk], tp.V[kk] * gw, tp.dx[kk]);
            else if (correctedP) gradP += (p_[j] - pi) * weights_.b[tp.first + kk];
            else a -= (mj * (pOverRho2 + pOverRho2_[j])) * gw;
            if constexpr (Artificial || Laminar) {
                const Vec<Dim> d = tp.dx[kk]; // x_j - x_i
                Vec<Dim> vj = v_[j];
                if constexpr (Walls) {
                    if (j >= nf) vj = wallVisc[j - nf];
                }
                const Vec<Dim> vij = vi - vj;
                const Real r2 = d.squaredNorm();
                const Real xv = -vij.dot(d); // x_ij . v_ij
                if constexpr (Artificial) {
                    const bool wallPair = Walls && j >= nf;
                    if (riemann) {
                        // The linearised Riemann solver's p* - (p_i + p_j)/2 = rho_ij beta dU / 2
                        // (Zhang, Hu & Adams 2017), dU = (v_i - v_j) . e_ij > 0 compressing,
                        // e_ij = (x_j - x_i)/r; the limiter beta = min(eta dU, c0) keeps it off
                        // slow, smooth flow. Its pair force (2 p* in the pressure force's place)
                        // is antisymmetric: momentum is conserved, energy dissipated. A wall
                        // moves with the tangential part of the fluid's velocity next to it
                        // (wallSlip_): it damps the approach, not the flow along it.
                        Real dU = -xv;
                        if constexpr (Walls) {
                            if (wallPair) dU = alphaWalls ? (vi - wallSlip_[j - nf]).dot(d) : 0.0;
                        }
                        dU /= std::sqrt(r2);
                        if (dU > 0) {
                            const Real beta = std::min(riemannEta * dU, c0);
                            a -= (mj * 0.5 * (rhoi + rhoj) * beta * dU / (rhoi * rhoj)) * gw;
                        }
                    } else if (xv < 0 && (alphaWalls || !wallPair)) {
                        // Monaghan (1992), approaching pairs only (and fluid pairs only with walls
                        // no): Pi_ij = -alpha c0 mu_ij / rho_ij, mu_ij = h x.v / (r^2 + eta^2), one
                        // division (two in a row held the pass up).
                        const Real piij = -alpha * c0 * h * xv / ((r2 + eta2) * (0.5 * (rhoi + rhoj)));
                        a -= (mj * piij) * gw;
                    }
                }
                if constexpr (Laminar) {
                    // Morris et al. (1997): sum_j m_j (mu_i + mu_j)/(rho_i rho_j) x_ij.gradW/(r^2 + eta^2) v_ij,
                    // renormalised (correctedTerms viscosity) by the pair's mean of the scales
                    // s_i = Dim / sum_j V_j d_ij . grad W_ij (walls: s_i), which keeps it antisymmetric.
                    Real scale = 1.0;
                    if (renormalised) scale = Walls && j >= nf ? viscousScale_[ii] : 0.5 * (viscousScale_[ii] + viscousScale_[j]);
                    a += (scale * mj * twoMu * (-d.dot(gw)) / (rhoi * rhoj * (r2 + laminarEta2))) * vij;
                }
            }
        }
        if (operatorP) gradP = ops_.G[ii] * sumP;
        if (correctedP) a -= gradP / rhoi;
        if (conservativeP) a += fromNeighbours / m_[ii];
        if constexpr (Gravity) a += g;
        acc[ii] = a;
        if constexpr (DensityGradient) {
            if constexpr (Grad == Operators) gradRho = ops_.G[ii] * sumRho;
            gradRho_[ii] = gradRho;
        }
    }
}

template <int Dim>
template <bool Diffusion, bool Walls, int Grad>
void WcsphSolver<Dim>::continuityPass(std::size_t first, std::size_t count, const Vec<Dim>* v)
{
    auto& f = s_.fluid;
    auto& drhoOut = *densityRate_;
    const std::size_t nf = f.size();
    // Locals, as in momentumPass (delta-SPH's density gradient; the pairs through TargetPairs).
    const Vec<Dim>* const gradRho = gradRho_.data();
    const Real eta2 = 0.01 * h_ * h_;
    const Real diffusionCoefficient = settings_.delta * h_ * eos_->c0();
    const bool deltaSph = settings_.diffusion == WcsphSettings::Diffusion::DeltaSph;
    const bool riemann = settings_.diffusion == WcsphSettings::Diffusion::Riemann;
    const Real c0 = eos_->c0();
    using Ops = GradientOperators<Dim>;
    using SumsOfVelocity = Eigen::Matrix<Real, Ops::columns, Dim>;
    PairScratch scratch;
    // The reverse form's divergence, -sum_j (V_j / V_i) b_ji . (v_j - v_i), the neighbour's
    // operator (walls: b_ij, their mirror).
    const bool reverse = Grad != Plain && settings_.form == WcsphSettings::Form::Reverse;

    for (std::size_t ii = first; ii < first + count; ++ii) {
        const Real rhoi = rho_[ii];
        const Real Vi = vol_[ii];
        const Vec<Dim> vi = v[ii];
        Real divV = 0.0, diffusion = 0.0;
        SumsOfVelocity sumV = SumsOfVelocity::Zero(); // operators: the pair sums of each v component
        const TargetPairs tp = pairsOf(ii, scratch);
        for (std::size_t kk = 0; kk < tp.count; ++kk) {
            const std::size_t j = std::size_t(tp.j[kk]);
            if (j == ii) continue;
            Vec<Dim> vj = v[j];
            if constexpr (Walls && Grad != Plain) {
                if (j >= nf) vj = wallSlip_[j - nf];
            }
            if (reverse && (!Walls || j < nf)) {
                divV -= (tp.V[kk] / Vi) * reverseWeight(tp, kk, ii, j).dot(vj - vi);
            } else if constexpr (Grad == Operators) {
                const Vec<Dim> dv = vj - vi;
                const Real wv = tp.W[kk] * tp.V[kk];
                sumV.row(0) += wv * dv.transpose();
                sumV.template middleRows<Dim>(1).noalias() += (tp.V[kk] * tp.gradW[kk]) * dv.transpose();
                if (momentSums_) sumV.template bottomRows<Dim>().noalias() += (wv * tp.dx[kk]) * dv.transpose();
            } else {
                divV += gradientWeight<Grad>(tp, kk).dot(vj - vi);
            }
            if constexpr (Diffusion) {
                if (riemann) {
                    // The Riemann solver's u* - (u_L + u_R)/2 = (p_L - p_R) / (2 rho_ij c0) along
                    // e_ij in the continuity equation 2 rho_i sum_j V_j (v_i - v*) . grad W:
                    // -rho_i/(rho_ij c0) sum_j V_j (p_i - p_j) e_ij . grad W_ij, a pressure
                    // diffusion (e_ij . grad W_ij = d . grad W / r >= 0). With the walls too:
                    // their extrapolated pressure carries the hydrostatic gradient, so a particle
                    // at rest on the floor sees no difference to diffuse (fluid pairs alone took
                    // one next to the floor below 0.7 rho0 at a surge front, dx 0.01).
                    const Vec<Dim> d = tp.dx[kk];
                    const Real eGradW = d.dot(tp.gradW[kk]) / std::sqrt(d.squaredNorm());
                    diffusion -= tp.V[kk] * (p_[ii] - p_[j]) * eGradW / (0.5 * (rhoi + rho_[j]) * c0);
                } else if (!Walls || j < nf) { // density diffusion between fluid particles only
                    const Vec<Dim> d = tp.dx[kk];
                    Vec<Dim> psi = (2.0 * (rho_[j] - rhoi) / (d.squaredNorm() + eta2)) * d;
                    if (deltaSph) psi -= gradRho[ii] + gradRho[j];
                    diffusion += tp.V[kk] * psi.dot(tp.gradW[kk]);
                }
            }
        }
        if constexpr (Grad == Operators) divV += (ops_.G[ii] * sumV).trace(); // sum_a d v_a / d x_a
        drhoOut[ii] = -rhoi * divV + (Diffusion ? (riemann ? rhoi * diffusion : diffusionCoefficient * diffusion) : 0.0);
    }
}

template class WcsphSolver<1>;
template class WcsphSolver<2>;
template class WcsphSolver<3>;

} // namespace sph
