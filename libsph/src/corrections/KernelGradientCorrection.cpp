// Bonet-Lok kernel gradient correction (`kernelGradientCorrection`), see
// KernelGradientCorrection.hpp. Keywords: type, maxConditionNumber.
#include "KernelGradientCorrection.hpp"

#include "LocalApproximations.hpp"

namespace sph {

KernelGradientCorrection::KernelGradientCorrection(const Dictionary& dict)
    : CorrectionOf(dict), minRcond_(local::readMinRcond(dict))
{
}

template <int Dim, class Pairs, class Out>
void KernelGradientCorrection::computeWeights(const PairData<Dim>& p, const Pairs& pairs,
                                              Out& w) const
{
    local::forEachTarget(p, targetBalance(), [&](std::size_t i) {
        if (local::kernelGradientCorrectionWeights(p, i, pairs, minRcond_, w)) return;
        w.level[i] = 1;
        if (local::cspmWeights(p, i, pairs, minRcond_, w)) return;
        w.level[i] = 2;
        local::sphWeights(p, i, pairs, w);
    });
}

} // namespace sph

namespace {
const sph::Register<sph::Correction, sph::KernelGradientCorrection> reg{
    "kernelGradientCorrection",
    "Bonet-Lok kernel gradient correction with Shepard values (Bonet & Lok 1999)"};
} // namespace
