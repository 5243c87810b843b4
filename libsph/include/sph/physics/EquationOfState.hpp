#pragma once
// Equations of state p(rho) of a weakly compressible fluid, selected from
// `equationOfState { type tait; c0 44.3; gamma 7; backgroundPressure 0; minPressure 0; }` in
// constant/physicalProperties. Solvers call the batched forms once per step.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Registry.hpp"
#include "sph/core/Types.hpp"

#include <memory>
#include <vector>

namespace sph {

class SPH_EXPORT EquationOfState {
public:
    // rho0 comes from constant/physicalProperties (it is shared with other models).
    using Registry = sph::Registry<EquationOfState, const Dictionary&, Real>;
    static Registry& registry();
    static std::unique_ptr<EquationOfState> New(const Dictionary& dict, Real rho0);

    EquationOfState(const Dictionary& dict, Real rho0);
    virtual ~EquationOfState() = default;

    Real rho0() const { return rho0_; }
    Real c0() const { return c0_; }            // reference speed of sound
    Real backgroundPressure() const { return pb_; }
    // Pressures below this are clipped to it (`minPressure`, default: no clipping). Water at
    // atmospheric pressure cannot hold the tension that a weakly compressible fluid develops
    // when it expands (p = -0.8 B at rho = 0.8 rho0): with minPressure 0 splashes and thin
    // sheets do not pull themselves into pairs (the tensile instability).
    Real minPressure() const { return pmin_; }

    virtual Real pressure(Real rho) const = 0;
    virtual Real density(Real p) const = 0;    // inverse, for wall particles and initial states
    virtual Real soundSpeed(Real rho) const = 0;
    // p[i] = pressure(rho[i]) for n values (one virtual call per set).
    virtual void pressures(std::size_t n, const Real* rho, Real* p) const;

private:
    Real rho0_;
    Real c0_;
    Real pb_;
    Real pmin_;
};

} // namespace sph
