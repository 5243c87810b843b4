// `dropletShape`: kinetic energy, curvature, Laplace pressure and radii of a droplet.
#include "DropletShape.hpp"

#include "sph/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sph {

DropletShape::DropletShape(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context), surfaceOffset_(dict.getOptional<Real>("surfaceOffset"))
{
    if (surfaceOffset_ && !(*surfaceOffset_ >= 0)) dict.error("surfaceOffset", "surfaceOffset must be >= 0");
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    openFile({"kineticEnergy", "meanCurvature", "curvatureStd", "pressureInside", "radiusMin", "radiusMax",
              "equivalentRadius"});
}

template <int Dim>
void DropletShape::writeRow(const FluidSystem<Dim>& s)
{
    const auto& f = s.fluid;
    if (!f.hasScalar("curvature") || !f.hasInteger("freeSurface")) {
        throw Error("Function object '" + name() + "' (dropletShape) needs the fields curvature and freeSurface"
                    " of a surface-tension model (dropletSolver with constant/physicalProperties surfaceTension)");
    }
    const auto& kappa = f.scalar("curvature");
    const auto& surface = f.integer("freeSurface");
    const std::size_t n = f.size();

    Real kinetic = 0.0, mass = 0.0, area = 0.0;
    Vec<Dim> centre = Vec<Dim>::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        kinetic += 0.5 * f.mass[i] * f.velocity[i].squaredNorm();
        mass += f.mass[i];
        centre += f.mass[i] * f.position[i];
        area += f.mass[i] / f.density[i];
    }
    centre /= std::max(mass, std::numeric_limits<Real>::min());
    const Real R = Dim == 1 ? 0.5 * area
                 : Dim == 2 ? std::sqrt(area / M_PI)
                            : std::cbrt(3.0 * area / (4.0 * M_PI));

    const Real offset = surfaceOffset_ ? *surfaceOffset_ : 0.5 * s.dx;
    Real sum = 0.0, sum2 = 0.0, rMin = std::numeric_limits<Real>::quiet_NaN(), rMax = rMin;
    Index count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!surface[i]) continue;
        const Real k = Dim > 1 ? kappa[i] / (1.0 + kappa[i] * offset / (Dim - 1)) : kappa[i];
        sum += k;
        sum2 += k * k;
        const Real r = (f.position[i] - centre).norm();
        rMin = count == 0 ? r : std::min(rMin, r);
        rMax = count == 0 ? r : std::max(rMax, r);
        ++count;
    }
    const Real mean = count > 0 ? sum / Real(count) : std::numeric_limits<Real>::quiet_NaN();
    const Real spread = count > 0 ? std::sqrt(std::max(sum2 / Real(count) - mean * mean, 0.0)) : mean;

    Real pSum = 0.0;
    Index pCount = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if ((f.position[i] - centre).norm() < R - 3.0 * f.h[i]) {
            pSum += f.pressure[i];
            ++pCount;
        }
    }
    const Real pInside = pCount > 0 ? pSum / Real(pCount) : std::numeric_limits<Real>::quiet_NaN();
    file_->write(s.time, {kinetic, mean, spread, pInside, rMin, rMax, R});
}

template void DropletShape::writeRow<1>(const FluidSystem<1>&);
template void DropletShape::writeRow<2>(const FluidSystem<2>&);
template void DropletShape::writeRow<3>(const FluidSystem<3>&);

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::DropletShape> reg{
    "dropletShape", "Droplet kinetic energy, surface curvature, Laplace pressure and radii"};
} // namespace
