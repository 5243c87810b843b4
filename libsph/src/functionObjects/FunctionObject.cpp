// Function-object base: registry, construction of a `functions { }` dictionary, write control.
#include "sph/functionObjects/FunctionObject.hpp"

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
                                                                 const FunctionObjectContext& context)
{
    std::vector<std::unique_ptr<FunctionObject>> out;
    for (const std::string& name : functions.keys()) {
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

} // namespace sph
