// Finite particle method (`fpm`), see Fpm.hpp. Keywords: type, maxConditionNumber.
#include "Fpm.hpp"

#include "LocalApproximations.hpp"

namespace sph {

Fpm::Fpm(const Dictionary& dict) : CorrectionOf(dict), minRcond_(local::readMinRcond(dict)) {}

template <int Dim, class Pairs, class Out>
void Fpm::computeWeights(const PairData<Dim>& p, const Pairs& pairs, Out& w) const
{
    local::forEachTarget(p, targetBalance(), [&](std::size_t i) {
        if (local::fpmWeights(p, i, pairs, minRcond_, w)) return;
        w.level[i] = 1;
        if (local::cspmWeights(p, i, pairs, minRcond_, w)) return;
        w.level[i] = 2;
        local::sphWeights(p, i, pairs, w);
    });
}

} // namespace sph

namespace {
const sph::Register<sph::Correction, sph::Fpm> reg{
    "fpm", "Finite particle method, first-order consistent (Liu, Xie & Liu 2005)"};
} // namespace
