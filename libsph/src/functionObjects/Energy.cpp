// `energy`: kinetic and gravitational potential energy of the fluid.
#include "Energy.hpp"
#include "core/ThreadBlocks.hpp"

#include <vector>

namespace sph {

Energy::Energy(const std::string& name, const Dictionary& dict,
               const FunctionObjectContext& context)
    : FunctionObjectOf(name, dict, context),
      referenceLevel_(dict.getOrDefault<Real>("referenceLevel", 0.0))
{
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    file_.emplace(context.caseRoot, name, context.startTime,
                  std::vector<std::string>{"kinetic", "potential", "total"}, context.restart);
}

template <int Dim>
void Energy::writeRow(const FluidSystem<Dim>& s)
{
    const auto& f = s.fluid;
    const Real g = s.gravity.norm();
    Real kinetic = 0.0;
    Real potential = 0.0;
    const Index n = Index(f.size());
    // Every step, so in parallel (the sums' last bits then depend on the thread count).
#pragma omp parallel for reduction(+ : kinetic, potential) schedule(static) if (n >= parallelThreshold)
    for (Index k = 0; k < n; ++k) {
        const std::size_t i = std::size_t(k);
        kinetic += 0.5 * f.mass[i] * f.velocity[i].squaredNorm();
        // m |g| (height - reference), height = -g.x/|g|; written without dividing by |g|.
        potential += f.mass[i] * (-s.gravity.dot(f.position[i]) - g * referenceLevel_);
    }
    file_->write(s.time, {kinetic, potential, kinetic + potential});
}

template void Energy::writeRow<1>(const FluidSystem<1>&);
template void Energy::writeRow<2>(const FluidSystem<2>&);
template void Energy::writeRow<3>(const FluidSystem<3>&);

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::Energy> reg{
    "energy", "Kinetic, gravitational potential and total mechanical energy of the fluid"};
} // namespace
