// `columnHeight`: residual column height at the back wall, eta/(n^2 a) vs t sqrt(g/a)
// (Martin & Moyce 1952).
#include "ColumnHeight.hpp"

#include "SurgeFront.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace sph {

ColumnHeight::ColumnHeight(const std::string& name, const Dictionary& dict,
                           const FunctionObjectContext& context)
    : ReducingFunctionObjectOf(name, dict, context),
      H0_(dict.get<Real>("H")),
      a_(dict.get<Real>("L")),
      wallPosition_(dict.getOrDefault<Real>("wallPosition", 0.0)),
      floorPosition_(dict.getOrDefault<Real>("floorPosition", 0.0)),
      band_(dict.getOptional<Real>("band")),
      frontOffset_(dict.getOptional<Real>("frontOffset")),
      splashDistance_(dict.getOptional<Real>("splashDistance"))
{
    if (context.dimension < 2) {
        dict.error("type", "columnHeight needs a vertical axis: the case is 1D");
    }
    if (!(H0_ > 0.0)) dict.error("H", "H (the initial column height) must be positive");
    if (!(a_ > 0.0)) dict.error("L", "L (the initial column width) must be positive");
    if (band_ && !(*band_ > 0.0)) dict.error("band", "band must be positive");
    if (splashDistance_ && !(*splashDistance_ >= 0.0)) {
        dict.error("splashDistance", "splashDistance must be >= 0 (0 switches it off)");
    }
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    openFile({"height", "tau", "H"});
}

template <int Dim>
FunctionObject::Parts ColumnHeight::partsOf(const FluidSystem<Dim>& s, std::size_t owned) const
{
    if constexpr (Dim < 2) {
        throw Error("Function object '" + name() + "' (columnHeight) needs a 2D or 3D case");
    } else {
        const Real band = SurgeFront::lengthOrSpacings(band_, 2.0, s.dx, name(), "band");
        return {{}, {SurgeFront::outermost<Dim>(s.fluid.position, owned, Dim - 1, wallPosition_ + band, reach(s.dx))}};
    }
}

template <int Dim>
void ColumnHeight::totalsRow(const FluidSystem<Dim>& s, const Parts& total)
{
    const Real offset = SurgeFront::lengthOrSpacings(frontOffset_, 0.5, s.dx, name(), "frontOffset");
    const Real top = total.maxima.at(0);
    const Real height = std::isfinite(top) ? top - floorPosition_ + offset : std::numeric_limits<Real>::quiet_NaN();
    const Real g = s.gravity.norm();
    file_->write(s.time, {height, s.time * std::sqrt(g / a_), height / H0_});
}

Real ColumnHeight::reach(Real dx) const
{
    return SurgeFront::lengthOrSpacings(splashDistance_, 2.0, dx, name(), "splashDistance");
}

#define SPH_COLUMN_HEIGHT_INSTANTIATE(D)                                                          \
    template FunctionObject::Parts ColumnHeight::partsOf<D>(const FluidSystem<D>&, std::size_t) const; \
    template void ColumnHeight::totalsRow<D>(const FluidSystem<D>&, const Parts&);
SPH_COLUMN_HEIGHT_INSTANTIATE(1)
SPH_COLUMN_HEIGHT_INSTANTIATE(2)
SPH_COLUMN_HEIGHT_INSTANTIATE(3)
#undef SPH_COLUMN_HEIGHT_INSTANTIATE

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::ColumnHeight> reg{
    "columnHeight", "Residual column height at the back wall, eta/(n^2 a) vs t sqrt(g/a) "
                    "(Martin & Moyce 1952)"};
} // namespace
