#pragma once
// Tait (Cole 1948; Monaghan 1994 for SPH): p = B[(rho/rho0)^gamma - 1] + pb, B = c0^2 rho0 / gamma,
// c = c0 (rho/rho0)^((gamma-1)/2). Keywords: c0, gamma (default 7), backgroundPressure (0).
// Choose c0 >= 10 max|v| so that density varies by about 1% (dam break: 10 sqrt(2 g H)).
#include "sph/physics/EquationOfState.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

class TaitEquationOfState : public EquationOfState {
public:
    TaitEquationOfState(const Dictionary& dict, Real rho0);

    Real pressure(Real rho) const override
    {
        return std::max(B_ * (std::pow(rho / rho0(), gamma_) - 1.0) + backgroundPressure(), minPressure());
    }
    Real density(Real p) const override
    {
        return rho0() * std::pow((p - backgroundPressure()) / B_ + 1.0, 1.0 / gamma_);
    }
    Real soundSpeed(Real rho) const override { return c0() * std::pow(rho / rho0(), 0.5 * (gamma_ - 1.0)); }
    void pressures(std::size_t n, const Real* rho, Real* p) const override;

    Real gamma() const { return gamma_; }
    Real B() const { return B_; }

private:
    Real gamma_;
    Real B_;
};

} // namespace sph
