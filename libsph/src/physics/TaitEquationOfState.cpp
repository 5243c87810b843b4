#include "TaitEquationOfState.hpp"

#include <algorithm>

namespace sph {

TaitEquationOfState::TaitEquationOfState(const Dictionary& dict, Real rho0)
    : EquationOfState(dict, rho0), gamma_(dict.getOrDefault<Real>("gamma", 7.0))
{
    if (!(gamma_ >= 1.0)) dict.error("gamma", "gamma must be at least 1");
    B_ = c0() * c0() * rho0 / gamma_;
}

void TaitEquationOfState::pressures(std::size_t n, const Real* rho, Real* p) const
{
    const Real inv = 1.0 / rho0(), pb = backgroundPressure(), pmin = minPressure();
    if (gamma_ == 7.0) { // the common case, without pow
        for (std::size_t i = 0; i < n; ++i) {
            const Real r = rho[i] * inv, r2 = r * r, r4 = r2 * r2;
            p[i] = std::max(B_ * (r4 * r2 * r - 1.0) + pb, pmin);
        }
        return;
    }
    for (std::size_t i = 0; i < n; ++i) p[i] = std::max(B_ * (std::pow(rho[i] * inv, gamma_) - 1.0) + pb, pmin);
}

namespace {
const Register<EquationOfState, TaitEquationOfState> reg{"tait", "Tait p = B[(rho/rho0)^gamma - 1] + pb (Monaghan 1994)"};
}

} // namespace sph
