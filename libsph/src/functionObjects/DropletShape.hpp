#pragma once
// `dropletShape`: how far a droplet is from its equilibrium (a circle, or sphere, of equal area
// under the Laplace pressure sigma/R). Columns (postProcessing/<name>/<startTime>/<name>.dat):
//   kineticEnergy     sum_i 1/2 m_i |v_i|^2
//   meanCurvature     mean curvature of the free surface over the free-surface particles (fields
//   curvatureStd      `curvature`, `freeSurface` of the surface-tension model), and its standard
//                     deviation. The surface of the particle fluid lies `surfaceOffset` (default
//                     dx/2) outside the centres of its outermost particles: where generateParticles
//                     puts the faces of a block, and the boundary of the area sum_i V_i that
//                     defines equivalentRadius. The curvature a particle carries, -div(n^) at its
//                     centre, is that of the parallel curve through it (1/r_i on a circle), so it
//                     is moved to the surface: kappa_s = kappa / (1 + kappa surfaceOffset / (d - 1))
//                     in d dimensions. surfaceOffset 0 reports the particles' own curvature.
//   pressureInside    mean pressure of the particles closer than equivalentRadius - 3h to the
//                     centre of mass (the Laplace pressure; the outside pressure is 0)
//   radiusMin         smallest and largest distance of a free-surface particle from the centre
//   radiusMax         of mass (a particle that escapes the drop is a free-surface particle)
//   equivalentRadius  R of the circle (sphere) of the fluid's area sum_i m_i / rho_i
// In 2D the equilibrium is meanCurvature = 1/R, pressureInside = sigma/R, radiusMax - radiusMin
// -> 0 (to within the particles' spacing along the surface) and kineticEnergy -> 0.
//
// Keywords: type dropletShape; surfaceOffset (m, default dx/2); writeEvery (steps, default 1).
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"

#include <optional>
#include <string>

namespace sph {

class DropletShape : public FunctionObjectOf<DropletShape> {
public:
    // The surface tension model's fields too (dropletSolver is serial today).
    FieldsRead fieldsRead() const override { return {false, {"curvature", "freeSurface"}}; }
    DropletShape(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context);

    template <int Dim>
    void writeRow(const FluidSystem<Dim>& s);

private:
    std::optional<Real> surfaceOffset_;
};

} // namespace sph
