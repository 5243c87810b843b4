// The shared main of the applications (see Application.hpp).
#include "sph/case/Application.hpp"

#include "sph/core/BuildInfo.hpp"
#include "sph/core/Error.hpp"
#include "sph/core/Registry.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>

namespace sph {

std::vector<std::string> families()
{
    std::vector<std::string> out;
    for (const RegistryBase* r : RegistryBase::all()) out.push_back(r->family());
    std::sort(out.begin(), out.end());
    return out;
}

void listModels(const std::string& family, std::ostream& out)
{
    const RegistryBase* r = RegistryBase::find(family);
    if (!r) {
        std::string valid = "valid:";
        for (const auto& f : families()) valid += " " + f;
        throw Error("Unknown model family '" + family + "' (command line -list); " + valid
                    + didYouMean(family, families()));
    }
    std::size_t width = 0;
    for (const auto& m : r->models()) width = std::max(width, m.key.size());
    out << r->family() << " (" << r->size() << "):\n";
    for (const auto& m : r->models()) {
        out << "    " << std::left << std::setw(int(width) + 2) << m.key << m.summary << "  [" << m.origin << "]\n";
    }
}

int runApplication(Arguments& args, int argc, const char* const* argv,
                   const std::function<int(Case&, const Arguments&)>& body)
{
    try {
        args.parse(argc, argv);
        if (args.help()) {
            std::cout << args.usage();
            return 0;
        }
        if (args.version()) {
            std::cout << args.application() << " (libsph " << buildInfo::version << ")\n";
            return 0;
        }
        Case c(args);
        if (!args.list().empty()) {
            listModels(args.list(), std::cout);
            return 0;
        }
        const int rc = body(c, args);
        if (rc == 0) {
            try {
                c.checkOverridesUsed();
            } catch (const Error& e) {
                std::cerr << "Warning: " << e.what() << "\n";
            }
        }
        return rc;
    } catch (const Error& e) {
        std::cout.flush();
        std::cerr << "\n--> " << args.application() << " FATAL ERROR:\n" << e.what() << "\n" << std::endl;
        return 1;
    } catch (const std::exception& e) {
        std::cout.flush();
        std::cerr << "\n--> " << args.application() << " FATAL ERROR (unexpected): " << e.what() << "\n" << std::endl;
        return 2;
    }
}

} // namespace sph
