#pragma once
// `columnHeight`: the residual height of a collapsing column at its back wall, in Martin & Moyce
// (1952) scaling (Phil. Trans. R. Soc. A 244:312; methods-reference.md §4.1; Ocellaris'
// plot_dam_break.py): H = eta / H0 against tau = t sqrt(g / a), with eta the height of the water
// at the wall, H0 = n^2 a the initial height (n^2 = 2: H0 = 2 a), a = L the initial width and
// g = |gravity| (no factor n in tau, unlike the front's T). Columns: time height tau H.
//
//   height = max { y_i : x_i < wallPosition + band } - floorPosition + frontOffset
// over fluid particles, y being the last coordinate (y in 2D, z in 3D; 1D is an error) and x the
// first. The band (default 2 dx) holds the two particle columns next to the wall. frontOffset
// (default dx/2) and splashDistance (default 2 dx, 0 = off) are those of surgeFront, for the same
// reasons: the column's edge is half a spacing above the top particle centre (H(0) = 1 for a
// column of centres dx/2 ... H0 - dx/2), and a lone splash particle in the band is not the column.
// NaN height (and H) if no particle qualifies.
//
// Keywords: type columnHeight; H (initial height, required, > 0); L (initial width a, required,
// > 0); wallPosition (default 0); floorPosition (default 0); band (default 2 dx, > 0);
// frontOffset (default 0.5 dx); splashDistance (default 2 dx); writeEvery (steps, default 1).
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"

#include <optional>
#include <string>

namespace sph {

class ColumnHeight : public ReducingFunctionObjectOf<ColumnHeight> {
public:
    ColumnHeight(const std::string& name, const Dictionary& dict,
                 const FunctionObjectContext& context);

    Real reach(Real dx) const override;
    template <int Dim>
    Parts partsOf(const FluidSystem<Dim>& s, std::size_t owned) const;
    template <int Dim>
    void totalsRow(const FluidSystem<Dim>& s, const Parts& total);

private:
    Real H0_;
    Real a_;
    Real wallPosition_;
    Real floorPosition_;
    std::optional<Real> band_;
    std::optional<Real> frontOffset_;
    std::optional<Real> splashDistance_;
};

} // namespace sph
