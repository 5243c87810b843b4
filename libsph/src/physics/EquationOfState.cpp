// Equation-of-state base: registry and the coefficients every model shares.
#include "sph/physics/EquationOfState.hpp"

#include <algorithm>
#include <limits>

namespace sph {

EquationOfState::Registry& EquationOfState::registry()
{
    static Registry r{"equationsOfState", "equationOfState"};
    return r;
}

std::unique_ptr<EquationOfState> EquationOfState::New(const Dictionary& dict, Real rho0)
{
    return registry().select(dict, dict, rho0);
}

EquationOfState::EquationOfState(const Dictionary& dict, Real rho0)
    : rho0_(rho0), c0_(dict.get<Real>("c0")), pb_(dict.getOrDefault<Real>("backgroundPressure", 0.0)),
      pmin_(dict.getOrDefault<Real>("minPressure", -std::numeric_limits<Real>::infinity()))
{
    if (!(rho0_ > 0)) dict.error("", "rho0 must be positive (constant/physicalProperties)");
    if (!(c0_ > 0)) dict.error("c0", "The speed of sound c0 must be positive");
}

void EquationOfState::pressures(std::size_t n, const Real* rho, Real* p) const
{
    for (std::size_t i = 0; i < n; ++i) p[i] = std::max(pressure(rho[i]), pmin_);
}

} // namespace sph
