// `probes`: Shepard-interpolated pressure at fixed points; NaN where the point is dry.
#include "Probes.hpp"
#include "ShepardWeight.hpp"

#include "sph/particles/NeighbourList.hpp"

#include <cmath>
#include <limits>

namespace sph {

Probes::Probes(const std::string& name, const Dictionary& dict,
               const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context),
      points_(dict.get<std::vector<std::vector<Real>>>("points")),
      pointsWhere_(dict.where("points")),
      radius_(dict.getOptional<Real>("radius"))
{
    if (points_.empty()) dict.error("points", "probes needs at least one point in 'points'");
    const Value& list = dict.entry("points").values.front();
    for (std::size_t k = 0; k < points_.size(); ++k) {
        if (points_[k].size() == std::size_t(context.dimension)) continue;
        const Value& p = list.items[k];
        throw Error("Probe point " + std::to_string(k) + " " + p.str() + " has "
                    + std::to_string(points_[k].size()) + " components, but the case is "
                    + std::to_string(context.dimension) + "D, in " + p.location.str()
                    + ", entry '" + (dict.path().empty() ? "" : dict.path() + "/") + "points'");
    }
    if (radius_ && !(*radius_ > 0.0)) dict.error("radius", "radius must be positive");
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    std::vector<std::string> columns;
    for (std::size_t k = 0; k < points_.size(); ++k) columns.push_back("p" + std::to_string(k));
    file_.emplace(context.caseRoot, name, context.startTime, columns, context.restart);
}

template <int Dim>
void Probes::writeRow(const FluidSystem<Dim>& s)
{
    std::vector<Vec<Dim>> x(points_.size());
    for (std::size_t k = 0; k < points_.size(); ++k) {
        if (points_[k].size() != std::size_t(Dim)) {
            throw Error("Function object '" + name() + "': the probe points of " + pointsWhere_
                        + " have " + std::to_string(points_[k].size())
                        + " components, but the case is " + std::to_string(Dim) + "D");
        }
        for (int d = 0; d < Dim; ++d) x[k][d] = points_[k][d];
    }
    if (!radius_ && !(s.dx > 0.0)) {
        throw Error("Function object '" + name() + "': radius defaults to 2.6 dx, but the"
                    " particle spacing dx is not set (give radius explicitly)");
    }
    const Real radius = radius_ ? *radius_ : 2.6 * s.dx;
    const auto& f = s.fluid;

    std::vector<Real> p(x.size(), std::numeric_limits<Real>::quiet_NaN());
    if (f.size() > 0) {
        const CellGrid<Dim> grid(f.position, radius, s.periodic); // minimum-image pairs across periodic axes
        NeighbourList near;
        findNeighbours(grid, f.position, x, radius, near);
        for (std::size_t k = 0; k < x.size(); ++k) {
            Real sumW = 0.0;
            Real sumWp = 0.0;
            for (const std::int32_t j : near[k]) {
                const Real V = f.mass[j] / f.density[j];
                if (!(V > 0.0) || !std::isfinite(V)) {
                    throw Error("Function object '" + name() + "': fluid particle "
                                + std::to_string(f.id[j]) + " has no volume (mass "
                                + std::to_string(f.mass[j]) + ", density "
                                + std::to_string(f.density[j]) + ")");
                }
                const Real w = shepardShape(s.periodic.minimumImage(f.position[j] - x[k]).norm(), radius) * V;
                sumW += w;
                sumWp += w * f.pressure[j];
            }
            if (sumW > 0.0) p[k] = sumWp / sumW;
        }
    }
    file_->write(s.time, p);
}

template void Probes::writeRow<1>(const FluidSystem<1>&);
template void Probes::writeRow<2>(const FluidSystem<2>&);
template void Probes::writeRow<3>(const FluidSystem<3>&);

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::Probes> reg{
    "probes", "Shepard-interpolated pressure at fixed points (NaN where dry)"};
} // namespace
