// sphInfo: what this libsph is and can do, and a dry run of a case.
//   sphInfo                 version, build options, every registered model of every family,
//                           and the plugins loaded (from -libs or the case's libs)
//   sphInfo -case DIR       additionally reads every dictionary of the case, loads its libs and
//                           builds every model it selects, reporting errors as the solvers would
//   sphInfo -list kernels   the models of one family
#include "sph/case/Application.hpp"
#include "sph/core/BuildInfo.hpp"
#include "sph/core/PluginLoader.hpp"

#include <iostream>

int main(int argc, char** argv)
{
    sph::Arguments args("sphInfo", "libsph version, build options, registered models; checks a case");
    return sph::runApplication(args, argc, argv, [&](sph::Case& c, const sph::Arguments& a) {
        using namespace sph::buildInfo;
        std::cout << "libsph " << version << "\n"
                  << "  build type   " << buildType << "\n"
                  << "  compiler     " << compiler << "\n"
                  << "  OpenMP       " << (SPH_WITH_OPENMP ? "on" : "off") << "\n"
                  << "  VTK " << vtkVersion << ", Eigen " << eigenVersion << ", Boost " << boostVersion << "\n"
                  << "  plugin path  $SPH_PLUGIN_PATH, then " << pluginInstallDir << "\n\n";
        for (const auto& family : sph::families()) {
            sph::listModels(family, std::cout);
            std::cout << "\n";
        }
        std::cout << "plugins loaded (" << sph::PluginLoader::loaded().size() << "):\n";
        for (const auto& p : sph::PluginLoader::loaded()) {
            std::cout << "    " << p.name << " -> " << p.path << " (" << p.models << " models; " << p.context << ")\n";
        }
        const bool isCase = a.casePath() != "." || c.has("system/controlDict");
        if (isCase) {
            std::cout << "\nchecking case " << c.root().string() << "\n";
            sph::checkCase(c, std::cout);
            std::cout << "case OK\n";
        }
        return 0;
    });
}
