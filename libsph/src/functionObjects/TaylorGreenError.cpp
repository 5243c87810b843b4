// `taylorGreenError`: velocity error against the exact Taylor-Green vortex (TaylorGreenError.hpp).
#include "TaylorGreenError.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

TaylorGreenError::TaylorGreenError(const std::string& name, const Dictionary& dict,
                                   const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context),
      U_(dict.getOrDefault<Real>("U", 1.0)),
      nu_(dict.get<Real>("nu")),
      L_(dict.getOrDefault<Real>("L", 1.0)),
      origin_(dict.getOrDefault<Vec<2>>("origin", Vec<2>::Zero()))
{
    if (context.dimension != 2) dict.error("type", "taylorGreenError is a 2D vortex", "the case is "
                                                    + std::to_string(context.dimension) + "D");
    if (!(U_ > 0)) dict.error("U", "U must be positive");
    if (!(nu_ >= 0)) dict.error("nu", "nu must not be negative");
    if (!(L_ > 0)) dict.error("L", "L must be positive (the period)");
    dict.checkUnknownKeys({"type"});
    openFile({"L2", "kineticEnergy", "kineticEnergyExact", "energyError", "maxSpeed", "maxSpeedExact"});
}

template <int Dim>
void TaylorGreenError::writeRow(const FluidSystem<Dim>& s)
{
    if constexpr (Dim != 2) {
        (void)s;
    } else {
        const auto& f = s.fluid;
        const Real pi = std::acos(-1.0);
        const Real k = 2.0 * pi / L_;
        const Real amplitude = U_ * std::exp(-2.0 * nu_ * k * k * s.time);
        // Serial sums in index order: the same bits on any thread count (a few times a run).
        Real err2 = 0.0, exact2 = 0.0, energy2 = 0.0, vmax = 0.0;
        for (std::size_t i = 0; i < f.size(); ++i) {
            const Vec<2> x = f.position[i] - origin_;
            const Vec<2> ve(amplitude * std::sin(k * x[0]) * std::cos(k * x[1]),
                            -amplitude * std::cos(k * x[0]) * std::sin(k * x[1]));
            const Vec<2>& v = f.velocity[i];
            err2 += f.mass[i] * (v - ve).squaredNorm();
            exact2 += f.mass[i] * ve.squaredNorm();
            energy2 += f.mass[i] * v.squaredNorm();
            vmax = std::max(vmax, v.norm());
        }
        const Real l2 = exact2 > 0 ? std::sqrt(err2 / exact2) : 0.0;
        const Real e = 0.5 * energy2, ee = 0.5 * exact2;
        file_->write(s.time, {l2, e, ee, ee > 0 ? e / ee - 1.0 : 0.0, vmax, amplitude});
    }
}

template void TaylorGreenError::writeRow<1>(const FluidSystem<1>&);
template void TaylorGreenError::writeRow<2>(const FluidSystem<2>&);
template void TaylorGreenError::writeRow<3>(const FluidSystem<3>&);

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::TaylorGreenError> reg{
    "taylorGreenError", "velocity and kinetic-energy error against the exact 2D Taylor-Green vortex"};
} // namespace
