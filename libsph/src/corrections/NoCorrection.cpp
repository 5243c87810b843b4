// Traditional SPH weights (`none`), see NoCorrection.hpp. Keywords: type.
#include "NoCorrection.hpp"

#include "LocalApproximations.hpp"

namespace sph {

NoCorrection::NoCorrection(const Dictionary& dict) : CorrectionOf(dict) {}

template <int Dim, class Pairs, class Out>
void NoCorrection::computeWeights(const PairData<Dim>& p, const Pairs& pairs,
                                  Out& w) const
{
    local::forEachTarget(p, targetBalance(), [&](std::size_t i) { local::sphWeights(p, i, pairs, w); });
}

} // namespace sph

namespace {
const sph::Register<sph::Correction, sph::NoCorrection> reg{
    "none", "Traditional SPH, no correction: a = W V, b = grad W V"};
} // namespace
