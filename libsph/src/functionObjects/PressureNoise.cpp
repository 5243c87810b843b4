// `pressureNoise`: RMS of the pressure minus its Shepard-smoothed value, see PressureNoise.hpp.
#include "PressureNoise.hpp"
#include "ShepardWeight.hpp"

#include "core/ThreadBlocks.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <cmath>
#include <vector>

namespace sph {

PressureNoise::PressureNoise(const std::string& name, const Dictionary& dict,
                             const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context), H_(dict.get<Real>("H")), radius_(dict.getOptional<Real>("radius"))
{
    if (!(H_ > 0)) dict.error("H", "H must be positive (the reference height of rho g H)");
    if (radius_ && !(*radius_ > 0)) dict.error("radius", "radius must be positive");
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    openFile({"rms", "rmsOverRhoGH"});
}

template <int Dim>
void PressureNoise::writeRow(const FluidSystem<Dim>& s)
{
    const auto& f = s.fluid;
    if (!radius_ && !(s.dx > 0)) {
        throw Error("Function object '" + name() + "': radius defaults to 2.6 dx, but dx is not set");
    }
    const Real radius = radius_ ? *radius_ : 2.6 * s.dx;
    Real sum2 = 0.0;
    if (f.size() > 0) {
        // Per-particle squares in parallel, summed in order: the same bits on any thread count.
        std::vector<Real> d2(f.size());
        const CellGrid<Dim> grid(f.position, radius, s.periodic); // minimum-image pairs across periodic axes
        NeighbourList near;
        findNeighbours(grid, f.position, f.position, radius, near);
        const Index n = Index(f.size());
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
        for (Index k = 0; k < n; ++k) {
            const std::size_t i = std::size_t(k);
            Real sumW = 0.0, sumWp = 0.0;
            for (const std::int32_t j : near[i]) {
                const std::size_t jj = std::size_t(j);
                const Real w = shepardShape(s.periodic.minimumImage(f.position[jj] - f.position[i]).norm(), radius) * f.mass[jj] / f.density[jj];
                sumW += w;
                sumWp += w * f.pressure[jj];
            }
            const Real d = f.pressure[i] - sumWp / sumW;
            d2[i] = d * d;
        }
        for (const Real v : d2) sum2 += v;
    }
    const Real rms = f.size() > 0 ? std::sqrt(sum2 / Real(f.size())) : 0.0;
    file_->write(s.time, {rms, rms / (s.rho0 * s.gravity.norm() * H_)});
}

template void PressureNoise::writeRow<1>(const FluidSystem<1>&);
template void PressureNoise::writeRow<2>(const FluidSystem<2>&);
template void PressureNoise::writeRow<3>(const FluidSystem<3>&);

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::PressureNoise> reg{
    "pressureNoise", "RMS of the pressure minus its Shepard-smoothed value (checkerboard measure)"};
} // namespace
