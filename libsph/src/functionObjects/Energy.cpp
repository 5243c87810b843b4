// `energy`: kinetic and gravitational potential energy of the fluid.
#include "Energy.hpp"
#include "core/ThreadBlocks.hpp"

#include <vector>

namespace sph {

Energy::Energy(const std::string& name, const Dictionary& dict,
               const FunctionObjectContext& context)
    : ReducingFunctionObjectOf(name, dict, context),
      referenceLevel_(dict.getOrDefault<Real>("referenceLevel", 0.0))
{
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    openFile({"kinetic", "potential", "total"});
}

template <int Dim>
FunctionObject::Parts Energy::partsOf(const FluidSystem<Dim>& s, std::size_t owned) const
{
    const auto& f = s.fluid;
    const Real g = s.gravity.norm();
    Real kinetic = 0.0;
    Real potential = 0.0;
    const Index n = Index(owned);
    // Every step, so in parallel (the sums' last bits then depend on the thread count).
#pragma omp parallel for reduction(+ : kinetic, potential) schedule(static) if (n >= parallelThreshold)
    for (Index k = 0; k < n; ++k) {
        const std::size_t i = std::size_t(k);
        kinetic += 0.5 * f.mass[i] * f.velocity[i].squaredNorm();
        // m |g| (height - reference), height = -g.x/|g|; written without dividing by |g|.
        potential += f.mass[i] * (-s.gravity.dot(f.position[i]) - g * referenceLevel_);
    }
    return {{kinetic, potential}, {}};
}

template <int Dim>
void Energy::totalsRow(const FluidSystem<Dim>& s, const Parts& total)
{
    const Real kinetic = total.sums.at(0), potential = total.sums.at(1);
    file_->write(s.time, {kinetic, potential, kinetic + potential});
}

#define SPH_ENERGY_INSTANTIATE(D)                                                              \
    template FunctionObject::Parts Energy::partsOf<D>(const FluidSystem<D>&, std::size_t) const; \
    template void Energy::totalsRow<D>(const FluidSystem<D>&, const Parts&);
SPH_ENERGY_INSTANTIATE(1)
SPH_ENERGY_INSTANTIATE(2)
SPH_ENERGY_INSTANTIATE(3)
#undef SPH_ENERGY_INSTANTIATE

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::Energy> reg{
    "energy", "Kinetic, gravitational potential and total mechanical energy of the fluid"};
} // namespace
