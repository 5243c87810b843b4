// The case checks of the model families that libsph selects from a case (run by sphInfo -case
// and by applications before they start). Each builds the model exactly as a solver would.
#include "sph/case/Case.hpp"
#include "sph/kernels/Kernel.hpp"

namespace sph {

namespace {

// The space dimension a case declares (system/particleDict `dimension`, default 2).
int caseDimension(Case& c)
{
    if (!c.has("system/particleDict")) return 2;
    return c.dict("system/particleDict").getOrDefault<int>("dimension", 2);
}

struct AddChecks {
    AddChecks()
    {
        addCaseCheck("kernel", [](Case& c, std::ostream& log) {
            if (!c.has("system/sphSchemes")) return;
            const Dictionary& schemes = c.dict("system/sphSchemes");
            if (const Dictionary* k = schemes.findSubDict("kernel")) {
                const auto kernel = Kernel::New(*k, caseDimension(c));
                log << "  kernel " << k->get<std::string>("type") << ": support " << kernel->support()
                    << " h, hOverDx " << kernel->hOverDx() << "\n";
            }
        });
    }
} addChecks;

} // namespace

} // namespace sph
