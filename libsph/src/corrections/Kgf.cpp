// Kernel gradient free SPH (`kgf`), see Kgf.hpp. Keywords: type, maxConditionNumber.
#include "Kgf.hpp"

#include "LocalApproximations.hpp"

namespace sph {

Kgf::Kgf(const Dictionary& dict) : CorrectionOf(dict), minRcond_(local::readMinRcond(dict)) {}

template <int Dim, class Pairs, class Out>
void Kgf::computeWeights(const PairData<Dim>& p, const Pairs& pairs, Out& w) const
{
    local::forEachTarget(p, targetBalance(), [&](std::size_t i) {
        if (local::kgfWeights(p, i, pairs, minRcond_, w)) return;
        w.level[i] = 1;
        if (local::kgfDiagonalWeights(p, i, pairs, minRcond_, w)) return;
        w.level[i] = 2;
        local::sphWeights(p, i, pairs, w);
    });
}

} // namespace sph

namespace {
const sph::Register<sph::Correction, sph::Kgf> reg{
    "kgf", "Kernel gradient free SPH, symmetric moment matrix (Huang, Lei, Liu & Peng 2015)"};
} // namespace
