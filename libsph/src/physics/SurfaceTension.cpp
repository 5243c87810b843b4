// Surface-tension base: the registry, run-time selection from constant/physicalProperties
// `surfaceTension { type ...; sigma ...; }`, the capillary time step, and the case check that
// lets `sphInfo -case` build the model as dropletSolver does. Keywords: type, sigma.
#include "sph/physics/SurfaceTension.hpp"

#include <cmath>
#include <ostream>

namespace sph {

SurfaceTension::Registry& SurfaceTension::registry()
{
    static Registry r{"surfaceTensionModels", "surfaceTension"};
    return r;
}

std::unique_ptr<SurfaceTension> SurfaceTension::New(const Dictionary& dict, const Dictionary& correction)
{
    return registry().select(dict, dict, correction);
}

std::unique_ptr<SurfaceTension> SurfaceTension::New(Case& c)
{
    const Dictionary& props = c.dict("constant/physicalProperties");
    const Dictionary& schemes = c.dict("system/sphSchemes");
    return New(props.subDict("surfaceTension"), schemes.subDict("correction"));
}

SurfaceTension::SurfaceTension(const Dictionary& dict)
    : type_(dict.get<std::string>("type")), sigma_(dict.get<Real>("sigma"))
{
    if (!(sigma_ > 0)) { // also rejects NaN
        dict.error("sigma", "The surface tension coefficient sigma must be positive (N/m)");
    }
}

Real SurfaceTension::stableStep(Real rho0, Real h) const
{
    return 0.25 * std::sqrt(rho0 * h * h * h / (2.0 * M_PI * sigma_));
}

namespace {

struct AddCheck {
    AddCheck()
    {
        addCaseCheck("surfaceTension", [](Case& c, std::ostream& log) {
            if (!c.has("constant/physicalProperties") || !c.has("system/sphSchemes")) return;
            if (!c.dict("constant/physicalProperties").found("surfaceTension")) return;
            const auto model = SurfaceTension::New(c);
            log << "  surfaceTension " << model->type() << ": sigma " << model->sigma() << " N/m\n";
        });
    }
} addCheck;

} // namespace

} // namespace sph
