// Function-object base: registry, construction of a `functions { }` dictionary, write control.
#include "sph/functionObjects/FunctionObject.hpp"

#include "sph/core/Error.hpp"

namespace sph {

const std::vector<std::string>& FunctionObject::stateFields()
{
    static const std::vector<std::string> fields{"position", "id", "velocity", "mass", "density",
                                                 "pressure", "volume", "h"};
    return fields;
}

FunctionObject::Registry& FunctionObject::registry()
{
    static Registry r{"functionObjects", "function object"};
    return r;
}

std::vector<std::unique_ptr<FunctionObject>> FunctionObject::New(const Dictionary& functions,
                                                                 const FunctionObjectContext& context,
                                                                 const std::vector<bool>& which)
{
    std::vector<std::unique_ptr<FunctionObject>> out;
    const std::vector<std::string> names = functions.keys();
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (!which.empty() && !(k < which.size() && which[k])) continue;
        const std::string& name = names[k];
        const Dictionary* d = functions.findSubDict(name);
        if (!d) functions.error(name, "Function object '" + name + "' must be a dictionary { type ...; }");
        out.push_back(registry().select(*d, name, *d, context));
    }
    return out;
}

FunctionObject::FunctionObject(const std::string& name, const Dictionary& dict,
                               const FunctionObjectContext& context)
    : name_(name), context_(context), writeEvery_(dict.getOrDefault<Index>("writeEvery", 1))
{
    if (writeEvery_ < 1) dict.error("writeEvery", "writeEvery must be at least 1 (steps)");
    if (dict.found("writeInterval")) {
        writeInterval_ = dict.get<Real>("writeInterval");
        if (!(writeInterval_ > 0)) dict.error("writeInterval", "writeInterval must be positive (s of simulated time)");
        if (dict.found("writeEvery")) {
            dict.error("writeInterval", "give writeEvery (steps) or writeInterval (s), not both");
        }
    }
}

void FunctionObject::openFile(const std::vector<std::string>& columns)
{
    if (context_.writes) file_.emplace(context_.caseRoot, name_, context_.startTime, columns, context_.restart);
}

namespace {
[[noreturn]] void notReducing(const std::string& name)
{
    throw Error("Function object '" + name + "' does not reduce from parts (FunctionObject::reduces)");
}
} // namespace

FunctionObject::Parts FunctionObject::parts(const FluidSystem<1>&, std::size_t) const { notReducing(name_); }
FunctionObject::Parts FunctionObject::parts(const FluidSystem<2>&, std::size_t) const { notReducing(name_); }
FunctionObject::Parts FunctionObject::parts(const FluidSystem<3>&, std::size_t) const { notReducing(name_); }
void FunctionObject::writeTotals(const FluidSystem<1>&, const Parts&) { notReducing(name_); }
void FunctionObject::writeTotals(const FluidSystem<2>&, const Parts&) { notReducing(name_); }
void FunctionObject::writeTotals(const FluidSystem<3>&, const Parts&) { notReducing(name_); }

} // namespace sph
