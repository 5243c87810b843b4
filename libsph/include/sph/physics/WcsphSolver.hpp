#pragma once
// Weakly compressible SPH (methods.md §4, methods-reference.md §3): the solver core shared by
// damBreakFoam and dropletSolver.
//
//   d rho_i/dt = -rho_i <div v>_i + delta h c0 sum_j V_j psi_ij . grad_i W_ij      (fluid j only)
//   d v_i/dt   = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij + viscous + g
//
// Where the selected correction (system/sphSchemes correction) is applied, and why
// (`correctedTerms (...)` in system/sphSchemes; default: densityGradient):
//  - densityGradient: the density gradient of delta-SPH (Antuono et al. 2010),
//    <grad rho>_i = sum_j b_ij (rho_j - rho_i), the renormalised gradient the scheme is defined
//    with; without it the diffusion term's correction is wrong wherever the support is truncated
//    (free surface, walls) and diffuses the hydrostatic stratification;
//  - divergence: the velocity divergence of the continuity equation, sum_j b_ij . (v_j - v_i).
//    Exact for linear velocity fields up to the free surface, but it is no longer the negative
//    adjoint of the symmetric pressure gradient, so the discrete acoustic energy is not conserved:
//    in our dam-break runs (dx = 0.02, cubic spline) fpm, kgf and cspm divergences all blew up
//    between t = 0.3 and 0.9 s, while plain SPH and densityGradient-only runs reached 2 s;
//  - pressureGradient: sum_j b_ij (p_j - p_i) / rho_i instead of the symmetric form, which
//    conserves momentum exactly and gives p = 0 at the free surface; a corrected pressure gradient
//    is not antisymmetric and drifts in long runs (methods-reference §1.8.2).
// At the free surface and in splashes the correction falls back per particle (fpm/kgf -> cspm ->
// none) as its degeneracy test decides; the level is written as the field `fallbackLevel`.
//
// Walls: fixed dummy particles (several layers) whose pressure is extrapolated from the fluid
// (Adami, Hu & Adams 2012, eq. 27) and whose density follows from the inverse equation of state;
// their velocity for the viscous terms is the no-slip extrapolation -sum v_f W / sum W.
//
// Time integration: drift-kick-drift with a staggered density (Zhang, Rezavand & Hu 2020), one
// neighbour search and two pair passes per step:
//   x += dt/2 v;  rho += dt/2 drho;  a = momentum(x, rho, v);  v += dt a;
//   drho = continuity(x, rho, v);  rho += dt/2 drho;  x += dt/2 v
// The rates of the last step are state (fields `acceleration`, `densityRate`), written to every
// time directory, so a restart continues exactly where the uninterrupted run was.
//
// Each step dispatches once to a pair loop specialised on the selected terms (density diffusion,
// artificial viscosity, laminar viscosity, walls, gravity, correction): terms a case does not
// select are not in its loop.
#include "sph/case/Case.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/ThreadBalance.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/NeighbourList.hpp"
#include "sph/physics/EquationOfState.hpp"
#include "sph/physics/FluidSystem.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sph {

template <int Dim>
class SurfaceForce; // surface tension (dropletSolver)

// Everything the solver reads from the case, gathered once (and checked for unknown keys).
struct SPH_EXPORT WcsphSettings {
    // constant/physicalProperties
    Real rho0 = 1000.0;
    Real mu = 0.0;                    // dynamic viscosity (Morris et al. 1997 laminar term)
    // system/sphSchemes
    enum class Diffusion { None, DeltaSph, MolteniColagrossi };
    Diffusion diffusion = Diffusion::DeltaSph;
    Real delta = 0.1;
    Real alpha = 0.0;                 // Monaghan artificial viscosity (0 = off)
    bool correctDivergence = false;       // correctedTerms (densityGradient) by default
    bool correctDensityGradient = true;
    bool correctPressureGradient = false;
    // system/sphSolution
    Real cfl = 0.25;                  // dt <= cfl h / (c0 + max|v|)
    Real viscousNumber = 0.125;       // dt <= viscousNumber h^2 / nu
    Real forceNumber = 0.25;          // dt <= forceNumber sqrt(h / max|a|)
    Real maxDeltaT = 1e300;
    Real minDeltaT = 1e-12;           // guard: a smaller step means the run has blown up
    Real densityMin = 0.5;            // guard: rho / rho0 must stay in [densityMin, densityMax]
    Real densityMax = 1.5;
    int splashNeighbours = 6;         // guard: particles with fewer neighbours are splashes,
                                      // outside the density band's scope
    bool hasDomain = false;           // guard: particles must stay in [domainMin, domainMax]
    std::vector<Real> domainMin, domainMax;
    // system/sphSolution neighbourSearch { skin 0.3; }: Verlet skin in units of h
    Real skin = 0.3;
};

struct StepReport {
    Real dt = 0.0;
    std::string limit;  // "cfl", "viscous", "force", "capillary", "maxDeltaT", "output"
};

template <int Dim>
class SPH_EXPORT WcsphSolver {
public:
    // Reads the schemes, properties and controls of the case; gravity comes from system.gravity.
    WcsphSolver(Case& c, FluidSystem<Dim>& system);
    ~WcsphSolver();

    const WcsphSettings& settings() const { return settings_; }
    const Kernel& kernel() const { return *kernel_; }
    const Correction& correction() const { return *correction_; }
    const EquationOfState& eos() const { return *eos_; }
    Real h() const { return h_; }

    // Computes the rates of the current state (at the start of a new run).
    void initialise(bool ratesFromState);

    // The largest stable step of the current state and which limit decides it.
    StepReport stableStep() const;

    // One step of size dt.
    void step(Real dt);

    // Evaluates acceleration and density rate of the current state (also updates pressure,
    // wall pressure and density, fallback levels).
    void evaluateRates();

    void setSurfaceForce(SurfaceForce<Dim>* f) { surface_ = f; }

    // Particle interactions of the last evaluation (fluid-target pairs).
    std::size_t pairs() const { return fluidList_.pairs(); }

    // The next step searches neighbours afresh (and re-sorts the particles), whatever the skin
    // says: called after every output, so that a restart from that output takes exactly the
    // steps the uninterrupted run takes.
    void requestNeighbourRebuild() { rebuild_ = true; }
    // Neighbour searches (Verlet list rebuilds) so far.
    std::size_t neighbourRebuilds() const { return rebuilds_; }

private:
    void prepare();    // sort, neighbours, wall pressure, pair data, correction weights
    void momentum();   // acceleration (and delta-SPH's density gradient)
    void continuity(); // density rate with the current velocity
    // How gradients are formed: plain SPH, the correction's per-pair weights, or its compact
    // per-particle operators (GradientOperators) applied to sums accumulated in the pair loop.
    enum Gradient { Plain = 0, PairWeights = 1, Operators = 2 };
    template <bool Artificial, bool Laminar, bool Walls, bool Gravity, int Grad, bool DensityGradient>
    void momentumPass();
    template <bool Diffusion, bool Walls, int Grad>
    void continuityPass();
    template <int Grad>
    Vec<Dim> gradientWeight(std::size_t k) const;
    int gradientMode(bool correctedTerm) const;
    void wallPressure();
    void wallSource(std::size_t iw, const Vec<Dim>& g, const Real* pairW, std::size_t first);
    void fluidPressures(); // the fluid's pressures from its densities
    bool needsRebuild() const;
    void rebuildNeighbours();
    void buildPairs();

    FluidSystem<Dim>& s_;
    WcsphSettings settings_;
    std::unique_ptr<Kernel> kernel_;
    std::unique_ptr<Correction> correction_;
    std::unique_ptr<EquationOfState> eos_;
    SurfaceForce<Dim>* surface_ = nullptr;
    Real h_ = 0.0;
    Real radius_ = 0.0;
    bool corrected_ = false;
    bool operators_ = false; // corrected_ through ops_ rather than weights_
    bool momentSums_ = false; // some operator reads the moment sums (KGF): accumulate them

    // Work arrays, reused every step (sources = fluid then wall particles).
    // Verlet lists: candidates within radius + skin at the last search (fluid targets: fluid and
    // wall sources; wall targets: fluid sources only), valid while no fluid particle has moved
    // more than skin / 2 since (walls are fixed). Every step keeps the candidates within the
    // kernel radius in fluidList_ (exactly the pairs a fresh search would find).
    CellGrid<Dim> grid_;
    NeighbourList verletFluid_, wallList_, fluidList_;
    NeighbourList wallCandidates_; // wall targets' search, fluid and wall sources
    std::vector<Vec<Dim>> xSearched_; // fluid positions at the last search
    Real skin_ = 0.0;
    bool rebuild_ = true;
    Real moved2_ = -1.0; // largest squared displacement since the search (step()'s drift; < 0: unknown)
    struct StepMaxima {
        Index step = -1; // the state's step number they belong to
        Real v2 = 0.0, a2 = 0.0;
    } maxima_; // max |v|^2 and |a|^2 of the end state of step(), for stableStep()
    std::size_t rebuilds_ = 0;
    int searchesSinceSort_ = 0;
    std::vector<Vec<Dim>> x_, v_;
    std::vector<Real> rho_, p_, m_;
    PairData<Dim> pairs_;
    Weights<Dim> weights_;
    GradientOperators<Dim> ops_;
    std::vector<Vec<Dim>> gradRho_;
    // The threads' split of each loop over the particles (ThreadBalance.hpp).
    ThreadBalance countBalance_, fillBalance_, wallBalance_, momentumBalance_, continuityBalance_;
    ThreadBalance driftBalance_, sourceBalance_, kickBalance_, endBalance_;
};

extern template class WcsphSolver<1>;
extern template class WcsphSolver<2>;
extern template class WcsphSolver<3>;

} // namespace sph
