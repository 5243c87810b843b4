// `surgeFront`: dam-break surge front x_f/L against t sqrt(2g/L) (Martin & Moyce 1952).
#include "SurgeFront.hpp"

#include "sph/particles/NeighbourList.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sph {

// A length keyword given in metres, or by default `spacings` particle spacings.
Real SurgeFront::lengthOrSpacings(const std::optional<Real>& value, Real spacings, Real dx,
                      const std::string& name, const char* key)
{
    if (value) return *value;
    if (!(dx > 0.0)) {
        throw Error("Function object '" + name + "': " + key + " defaults to "
                    + std::to_string(spacings) + " dx, but the particle spacing dx is not set"
                    + " (give " + key + " explicitly)");
    }
    return spacings * dx;
}

SurgeFront::SurgeFront(const std::string& name, const Dictionary& dict,
                       const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context),
      L_(dict.get<Real>("L")),
      wallPosition_(dict.getOrDefault<Real>("wallPosition", 0.0)),
      frontOffset_(dict.getOptional<Real>("frontOffset")),
      splashDistance_(dict.getOptional<Real>("splashDistance"))
{
    if (!(L_ > 0.0)) dict.error("L", "L (the initial column width) must be positive");
    if (splashDistance_ && !(*splashDistance_ >= 0.0)) {
        dict.error("splashDistance", "splashDistance must be >= 0 (0 switches it off)");
    }
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    file_.emplace(context.caseRoot, name, context.startTime,
                  std::vector<std::string>{"xFront", "T", "Z"}, context.restart);
}

template <int Dim>
Real SurgeFront::outermost(const std::vector<Vec<Dim>>& x, int axis,
                           const std::vector<char>& candidate, Real splashDistance)
{
    std::vector<std::int32_t> heap;
    heap.reserve(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (candidate.empty() || candidate[i]) heap.push_back(std::int32_t(i));
    }
    const auto lower = [&](std::int32_t a, std::int32_t b) { return x[a][axis] < x[b][axis]; };
    std::make_heap(heap.begin(), heap.end(), lower);

    // Candidates from the outermost inwards; an isolated one (no other particle within
    // splashDistance) is a splash. A scan per candidate: only the few outermost are tested, so
    // this is cheaper than a neighbour grid of all particles every step.
    const Real d2 = splashDistance * splashDistance;
    while (!heap.empty()) {
        std::pop_heap(heap.begin(), heap.end(), lower);
        const std::int32_t i = heap.back();
        heap.pop_back();
        if (splashDistance > 0.0) {
            bool near = false;
            for (std::size_t j = 0; j < x.size() && !near; ++j) {
                near = std::int32_t(j) != i && (x[j] - x[i]).squaredNorm() < d2;
            }
            if (!near) continue; // an isolated splash particle
        }
        return x[i][axis];
    }
    return std::numeric_limits<Real>::quiet_NaN();
}

template <int Dim>
void SurgeFront::writeRow(const FluidSystem<Dim>& s)
{
    const Real offset = lengthOrSpacings(frontOffset_, 0.5, s.dx, name(), "frontOffset");
    const Real splash = lengthOrSpacings(splashDistance_, 2.0, s.dx, name(), "splashDistance");
    const Real xFront = outermost<Dim>(s.fluid.position, 0, {}, splash) - wallPosition_ + offset;
    const Real g = s.gravity.norm();
    file_->write(s.time, {xFront, s.time * std::sqrt(2.0 * g / L_), xFront / L_});
}

#define SPH_SURGE_FRONT_INSTANTIATE(D)                                                          \
    template Real SurgeFront::outermost<D>(const std::vector<Vec<D>>&, int,                     \
                                           const std::vector<char>&, Real);                     \
    template void SurgeFront::writeRow<D>(const FluidSystem<D>&);
SPH_SURGE_FRONT_INSTANTIATE(1)
SPH_SURGE_FRONT_INSTANTIATE(2)
SPH_SURGE_FRONT_INSTANTIATE(3)
#undef SPH_SURGE_FRONT_INSTANTIATE

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::SurgeFront> reg{
    "surgeFront", "Dam-break surge front x/L vs t sqrt(2g/L) (Martin & Moyce 1952)"};
} // namespace
