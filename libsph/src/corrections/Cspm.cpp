// CSPM weights (`cspm`), see Cspm.hpp. Keywords: type, maxConditionNumber.
#include "Cspm.hpp"

#include "LocalApproximations.hpp"

namespace sph {

Cspm::Cspm(const Dictionary& dict) : CorrectionOf(dict), minRcond_(local::readMinRcond(dict)) {}

template <int Dim, class Pairs, class Out>
void Cspm::computeWeights(const PairData<Dim>& p, const Pairs& pairs, Out& w) const
{
    local::forEachTarget(p, targetBalance(), [&](std::size_t i) {
        if (local::cspmWeights(p, i, pairs, minRcond_, w)) return;
        local::sphWeights(p, i, pairs, w);
        w.level[i] = 1;
    });
}

} // namespace sph

namespace {
const sph::Register<sph::Correction, sph::Cspm> reg{
    "cspm", "Corrective SPH: Shepard values, diagonally normalised gradient (Chen & Beraun 1999)"};
} // namespace
