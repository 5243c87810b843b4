// `probes`: Shepard-interpolated pressure at fixed points, optionally from one side of a wall
// face; NaN where the point is dry.
#include "Probes.hpp"
#include "ShepardWeight.hpp"

#include "sph/particles/NeighbourList.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace sph {

namespace {

// "system/controlDict line 7, entry 'probes/normals'": where an item of a list entry is.
std::string itemWhere(const Dictionary& dict, const std::string& key, const Value& item)
{
    return item.location.str() + ", entry '" + (dict.path().empty() ? "" : dict.path() + "/") + key + "'";
}

// A wall normal: as many components as the case has dimensions, not zero (it gives the side).
void checkNormal(const std::vector<Real>& n, const std::string& what, const std::string& where, int dimension)
{
    if (n.size() != std::size_t(dimension)) {
        throw Error(what + " has " + std::to_string(n.size()) + " components, but the case is "
                    + std::to_string(dimension) + "D, in " + where);
    }
    Real square = 0.0;
    for (const Real c : n) square += c * c;
    if (!(square > 0.0) || !std::isfinite(square)) {
        throw Error(what + " is zero, in " + where + "; a normal points from the wall face into the "
                    "fluid whose pressure is sampled, e.g. (-1 0) on the face of a right wall");
    }
}

// `normals` (one per point) or `normal` (one for all), checked; empty if neither is given.
std::vector<std::vector<Real>> readNormals(const Dictionary& dict, std::size_t points, int dimension)
{
    const bool one = dict.found("normal"), each = dict.found("normals");
    if (one && each) {
        dict.error("normals", "Both normal and normals are given",
                   "give one normal for every point or normals, one per point, not both");
    }
    if (one) {
        const auto n = dict.get<std::vector<Real>>("normal");
        checkNormal(n, "The probe normal " + dict.entry("normal").values.front().str(),
                    dict.where("normal"), dimension);
        return std::vector<std::vector<Real>>(points, n);
    }
    if (!each) return {};
    const auto list = dict.get<std::vector<std::vector<Real>>>("normals");
    if (list.size() != points) {
        dict.error("normals", "There are " + std::to_string(list.size()) + " normals for "
                                  + std::to_string(points) + " points",
                   "give one normal per point, in the order of points, or one `normal` for all");
    }
    const Value& items = dict.entry("normals").values.front();
    for (std::size_t k = 0; k < list.size(); ++k) {
        checkNormal(list[k], "Probe normal " + std::to_string(k) + " " + items.items[k].str(),
                    itemWhere(dict, "normals", items.items[k]), dimension);
    }
    return list;
}

} // namespace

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
    normals_ = readNormals(dict, points_.size(), context.dimension);
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    std::vector<std::string> columns;
    for (std::size_t k = 0; k < points_.size(); ++k) columns.push_back("p" + std::to_string(k));
    openFile(columns);
}

template <int Dim>
void Probes::checkOutsideWalls(const FluidSystem<Dim>& s, const std::vector<Vec<Dim>>& x)
{
    // Once, at the first row: a point inside the cell of a wall particle (the cube of side dx
    // around it; the cells of a wall's lattice tile the wall, whose faces lie dx/2 outside its
    // outer particles) is inside the wall, where no fluid can be and a probe reads only what
    // leaks through: a typo in the coordinates, or a face point on the wrong side. A point on a
    // face lies on a cell's boundary and is accepted.
    wallsChecked_ = true;
    if (!(s.dx > 0.0) || s.wall.size() == 0) return;
    const Real limit = (0.5 - 1e-6) * s.dx;
    for (std::size_t k = 0; k < x.size(); ++k) {
        for (std::size_t j = 0; j < s.wall.size(); ++j) {
            const Vec<Dim> d = s.periodic.minimumImage(s.wall.position[j] - x[k]);
            if (d.cwiseAbs().maxCoeff() < limit) {
                std::ostringstream ss;
                ss << "Probe point " << k << " (" << x[k].transpose() << ") of " << pointsWhere_
                   << " lies inside a wall: in the cell (side dx = " << s.dx << ") of wall particle "
                   << s.wall.id[j] << " at (" << s.wall.position[j].transpose()
                   << "); put the point in the fluid or on the wall's face (dx/2 from its first layer),"
                      " with a normal pointing into the fluid";
                throw Error(ss.str());
            }
        }
    }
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
    // The normals have the points' number of components (checked when read).
    std::vector<Vec<Dim>> n(normals_.size());
    for (std::size_t k = 0; k < normals_.size(); ++k) {
        for (int d = 0; d < Dim; ++d) n[k][d] = normals_[k][d];
    }
    if (!radius_ && !(s.dx > 0.0)) {
        throw Error("Function object '" + name() + "': radius defaults to 2.6 dx, but the"
                    " particle spacing dx is not set (give radius explicitly)");
    }
    const Real radius = radius_ ? *radius_ : 2.6 * s.dx;
    const auto& f = s.fluid;
    if (!wallsChecked_) checkOutsideWalls(s, x);

    std::vector<Real> p(x.size(), std::numeric_limits<Real>::quiet_NaN());
    if (f.size() > 0) {
        const CellGrid<Dim> grid(f.position, radius, s.periodic); // minimum-image pairs across periodic axes
        NeighbourList near;
        findNeighbours(grid, f.position, x, radius, near);
        for (std::size_t k = 0; k < x.size(); ++k) {
            Real sumW = 0.0;
            Real sumWp = 0.0;
            for (const std::int32_t j : near[k]) {
                const Vec<Dim> r = s.periodic.minimumImage(f.position[j] - x[k]);
                if (!n.empty() && !(r.dot(n[k]) > 0.0)) continue; // behind the wall face
                const Real V = f.mass[j] / f.density[j];
                if (!(V > 0.0) || !std::isfinite(V)) {
                    throw Error("Function object '" + name() + "': fluid particle "
                                + std::to_string(f.id[j]) + " has no volume (mass "
                                + std::to_string(f.mass[j]) + ", density "
                                + std::to_string(f.density[j]) + ")");
                }
                const Real w = shepardShape(r.norm(), radius) * V;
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
