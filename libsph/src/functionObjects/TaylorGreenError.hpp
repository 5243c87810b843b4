#pragma once
// `taylorGreenError`: the fluid's velocity against the exact 2D Taylor-Green vortex,
//   u = U sin(k x) cos(k y) e^{-b t},   v = -U cos(k x) sin(k y) e^{-b t},
//   k = 2 pi / L,   b = 2 nu k^2   (= 8 pi^2 nu for L = 1),
// evaluated at the particles' positions (x, y measured from `origin`). Columns:
//   L2            sqrt( sum_i m_i |v_i - v_exact(x_i)|^2 / sum_i m_i |v_exact(x_i)|^2 )
//   kineticEnergy sum_i m_i |v_i|^2 / 2,  kineticEnergyExact the same of v_exact
//   energyError   kineticEnergy / kineticEnergyExact - 1 (the kinetic-energy decay error)
//   maxSpeed, maxSpeedExact   max |v_i| and U e^{-b t}
// Keywords: type taylorGreenError; U (1); nu (required: the kinematic viscosity of the case);
// L (1, the period); origin ((0 0)); writeEvery or writeInterval. 2D cases only.
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"

#include <string>

namespace sph {

class TaylorGreenError : public FunctionObjectOf<TaylorGreenError> {
public:
    TaylorGreenError(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context);

    template <int Dim>
    void writeRow(const FluidSystem<Dim>& s);

private:
    Real U_, nu_, L_;
    Vec<2> origin_;
};

} // namespace sph
