#pragma once
// `energy`: the mechanical energy of the fluid particles (wall particles are fixed and carry none):
//   kinetic   = sum_i 1/2 m_i |v_i|^2
//   potential = sum_i m_i |g| z_i,  z_i = -g.x_i / |g| - referenceLevel (height against gravity)
//   total     = kinetic + potential
// Columns: time kinetic potential total. In a closed tank the total can only fall (viscosity,
// artificial viscosity, density diffusion and particle impacts dissipate it), so its history
// measures the numerical dissipation of a scheme.
// Not included: the elastic (compression) energy of the weakly compressible fluid,
// sum_i m_i int p / rho^2 d rho, and the surface energy of surface tension; the total is
// therefore not exactly conserved even without dissipation. Without gravity the potential is 0.
//
// Keywords: type energy; referenceLevel (height of zero potential energy along -g, default 0);
// writeEvery (steps, default 1).
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"

#include <optional>
#include <string>

namespace sph {

class Energy : public ReducingFunctionObjectOf<Energy> {
public:
    Energy(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context);

    template <int Dim>
    Parts partsOf(const FluidSystem<Dim>& s, std::size_t owned) const;
    template <int Dim>
    void totalsRow(const FluidSystem<Dim>& s, const Parts& total);

private:
    Real referenceLevel_;
};

} // namespace sph
