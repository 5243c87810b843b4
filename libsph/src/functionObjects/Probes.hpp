#pragma once
// `probes`: the pressure at fixed points, by Shepard interpolation over the fluid particles
// (Shepard 1968; the `cspm` value weights of methods.md §2):
//   p(x) = sum_j p_j w(|x - x_j|) V_j / sum_j w(|x - x_j|) V_j,   |x - x_j| < radius,
// V_j = m_j / rho_j, with a fixed Wendland C2 shape w(s) = (1 - s)^4 (1 + 4 s), s = r / radius
// (the case's kernel is not needed: this is post-processing, and the normalisation cancels).
// Shepard is exact for constants; on a symmetric neighbourhood also for linear fields, elsewhere
// it errs by O(grad p . (weighted neighbour centroid - x)), the one-sided bias near a free
// surface or a wall included. A point with no fluid particle within the radius is dry: NaN.
// Wall particles are left out (their pressure is an extrapolation of the fluid's).
// Columns: time p0 p1 ... (one per point, in the order given).
//
// Keywords: type probes; points (list of points with as many components as the case has
// dimensions, e.g. `((0.1 0.05) (3 0.2))`, required, non-empty); radius (default 2.6 dx, i.e.
// the 2 h support of h = 1.3 dx, > 0); writeEvery (steps, default 1).
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sph {

class Probes : public FunctionObjectOf<Probes> {
public:
    Probes(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context);

    template <int Dim>
    void writeRow(const FluidSystem<Dim>& s);

private:
    std::vector<std::vector<Real>> points_;
    std::string pointsWhere_; // "system/controlDict line 4, entry 'probes/points'", for errors
    std::optional<Real> radius_;
};

} // namespace sph
