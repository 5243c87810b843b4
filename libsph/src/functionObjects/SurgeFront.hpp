#pragma once
// `surgeFront`: the leading edge of a dam-break surge along +x, in Martin & Moyce (1952) scaling
// (Phil. Trans. R. Soc. A 244:312; methods.md §5, methods-reference.md §4.1):
//   xFront = max_i x_i - wallPosition + frontOffset,   Z = xFront / L,   T = t sqrt(2 g / L),
// g = |gravity|, L the initial column width (n^2 = 2 column: height 2 L). Columns: time xFront T Z.
//
// Choices:
// - frontOffset (length, default dx/2): a particle stands for the volume dx^dim around its
//   centre, so the fluid ends half a spacing beyond the outermost centre. With the default the
//   initial column (centres at wallPosition + dx/2 ... L - dx/2) gives Z(0) = 1 exactly, as in
//   the experiment; `frontOffset 0;` gives PySPH's convention (max particle x).
// - splashDistance (length, default 2 dx; 0 switches it off): a particle counts for the front only
//   if another fluid particle lies closer than this. A lone particle ahead of the jet is spray,
//   and the experiment's front is the edge of the continuous water body; one particle of spray
//   would otherwise make the measured front jump ahead. Anything attached to the jet, even a one-particle film (neighbours at
//   about dx), still counts. The candidates are visited from the largest x down in batches of 1,
//   2, 4, ..., each found and tested by a parallel scan of the fluid: usually two scans per write.
//   In a -parallel run each process finds the outermost of its own particles (tested against
//   its halo too: splashDistance must be within a kernel radius, else the fluid is gathered)
//   and the run takes the maximum.
// If no fluid particle qualifies, xFront and Z are NaN.
//
// Keywords: type surgeFront; L (required, > 0); wallPosition (default 0); frontOffset
// (default 0.5 dx); splashDistance (default 2 dx); writeEvery (steps, default 1).
#include "sph/functionObjects/DataFile.hpp"
#include "sph/functionObjects/FunctionObject.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sph {

class SurgeFront : public ReducingFunctionObjectOf<SurgeFront> {
public:
    // A length keyword given in metres, or by default `spacings` particle spacings (shared
    // with columnHeight); an error naming the keyword when dx is not known.
    static Real lengthOrSpacings(const std::optional<Real>& value, Real spacings, Real dx,
                                 const std::string& name, const char* key);
    SurgeFront(const std::string& name, const Dictionary& dict,
               const FunctionObjectContext& context);

    Real reach(Real dx) const override { return lengthOrSpacings(splashDistance_, 2.0, dx, name(), "splashDistance"); }
    template <int Dim>
    Parts partsOf(const FluidSystem<Dim>& s, std::size_t owned) const;
    template <int Dim>
    void totalsRow(const FluidSystem<Dim>& s, const Parts& total);

    // The largest coordinate `axis` of the positions x[i], i < candidates, with x[i][0] < below
    // (every one if below is +infinity), skipping particles with no other point of x closer
    // than splashDistance (none skipped if it is 0); -infinity if none is left. Shared with
    // columnHeight (its band at the wall is the bound, tested in the scan instead of a mask
    // built by a pass of its own).
    template <int Dim>
    static Real outermost(const std::vector<Vec<Dim>>& x, std::size_t candidates, int axis, Real below,
                          Real splashDistance);

private:
    Real L_;
    Real wallPosition_;
    std::optional<Real> frontOffset_;
    std::optional<Real> splashDistance_;
};

} // namespace sph
