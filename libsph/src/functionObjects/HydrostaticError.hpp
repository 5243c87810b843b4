#pragma once
// `hydrostaticError`: how far a column at rest is from hydrostatic equilibrium,
//   e_i = | p_i - p0 - rho0 |g| (H - z_i) | / (rho0 |g| H),   z_i = -x_i . g / |g|,
// over the fluid particles below the free-surface band, z_i <= H - band: the band leaves out
// the particles whose kernel sums the surface truncates (its default, 3 dx, covers the 2.6 dx
// support of the cubic spline with h = 1.3 dx; give a wider kernel's support explicitly).
// H is the initial height of the free surface along -g (particleDict's freeSurface; the floor is
// at z = 0, as generateParticles lays out a column) and p0 the equation of state's pressure at
// rho0, its background pressure (read from the case's constant/physicalProperties: a -set of
// that file on the command line is not seen here). Wall particles are left out.
// Columns: time maxError rmsError particles (the max and the RMS of e_i, the count of particles
// used; NaN errors when there are none).
//
// A weakly compressible column is not exactly at rho0 g (H - z): each particle carries the
// weight of the fluid above it, rho0 g (H - z0) for its initial height z0, and sinks by the
// compression of the fluid below it. The error this leaves grows towards the surface, to about
// g H / (2 c0^2) of rho0 g H (0.5% for c0 = 10 sqrt(g H)).
//
// Keywords: type hydrostaticError; freeSurface (H in m, required, > 0); band (a length in m, as
// columnHeight's band, default 3 dx, in (0, H)); writeEvery or writeInterval.
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"
#include "sph/physics/EquationOfState.hpp"

#include <memory>
#include <optional>
#include <string>

namespace sph {

class HydrostaticError : public FunctionObjectOf<HydrostaticError> {
public:
    HydrostaticError(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context);

    template <int Dim>
    void writeRow(const FluidSystem<Dim>& s);

private:
    Real H_;
    std::optional<Real> band_;
    std::unique_ptr<EquationOfState> eos_; // for p0 = p(rho0)
};

} // namespace sph
