// `hydrostaticError`: max and RMS of |p - p0 - rho0 g (H - z)| / (rho0 g H) below the
// free-surface band, see HydrostaticError.hpp.
#include "HydrostaticError.hpp"

#include "SurgeFront.hpp"

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <limits>
#include <vector>

namespace sph {

namespace {

// The case's equation of state, for its pressure at rho0 (the FO context has no solver).
std::unique_ptr<EquationOfState> caseEquationOfState(const FunctionObjectContext& context,
                                                     const std::string& name)
{
    const std::filesystem::path file = context.caseRoot / "constant" / "physicalProperties";
    if (!std::filesystem::exists(file)) {
        throw Error("Function object '" + name + "' (hydrostaticError) takes p0 = p(rho0) from "
                    "the equation of state in constant/physicalProperties, which is missing (looked for "
                    + file.string() + ")");
    }
    const Dictionary props = Dictionary::read(file, "constant/physicalProperties");
    return EquationOfState::New(props.subDict("equationOfState"), props.get<Real>("rho0"));
}

} // namespace

HydrostaticError::HydrostaticError(const std::string& name, const Dictionary& dict,
                                   const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context),
      H_(dict.get<Real>("freeSurface")),
      band_(dict.getOptional<Real>("band"))
{
    if (!(H_ > 0.0)) {
        dict.error("freeSurface", "freeSurface (the initial height H of the free surface above the "
                                  "floor at 0, along -g) must be positive");
    }
    if (band_ && !(*band_ > 0.0 && *band_ < H_)) {
        dict.error("band", "band must be in (0, freeSurface): a length in m below the free surface "
                           "(default 3 dx), not a number of particle spacings");
    }
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    eos_ = caseEquationOfState(context, name);
    openFile({"maxError", "rmsError", "particles"});
}

template <int Dim>
void HydrostaticError::writeRow(const FluidSystem<Dim>& s)
{
    const Real g = s.gravity.norm();
    if (!(g > 0.0)) {
        throw Error("Function object '" + name() + "' (hydrostaticError) needs gravity: constant/g is zero");
    }
    const Real band = SurgeFront::lengthOrSpacings(band_, 3.0, s.dx, name(), "band");
    if (!(band < H_)) {
        throw Error("Function object '" + name() + "': the band (3 dx = " + std::to_string(band)
                    + " m) leaves no particle below the free surface at " + std::to_string(H_) + " m");
    }
    const Vec<Dim> up = -s.gravity / g;
    const Real p0 = eos_->pressure(s.rho0), rhoGH = s.rho0 * g * H_;
    const auto& f = s.fluid;
    // Serial, in particle order: one row per write interval, and the same bits on any thread count.
    Real maxError = 0.0, sum2 = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        const Real z = f.position[i].dot(up);
        if (z > H_ - band) continue;
        const Real e = std::abs(f.pressure[i] - p0 - s.rho0 * g * (H_ - z)) / rhoGH;
        if (e > maxError || std::isnan(e)) maxError = e; // a NaN pressure stays visible
        sum2 += e * e;
        ++n;
    }
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
    file_->write(s.time, {n > 0 ? maxError : nan, n > 0 ? std::sqrt(sum2 / Real(n)) : nan, Real(n)});
}

template void HydrostaticError::writeRow<1>(const FluidSystem<1>&);
template void HydrostaticError::writeRow<2>(const FluidSystem<2>&);
template void HydrostaticError::writeRow<3>(const FluidSystem<3>&);

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::HydrostaticError> reg{
    "hydrostaticError", "Max and RMS of |p - rho0 g (H - z)| / (rho0 g H) below the free-surface band"};
} // namespace
