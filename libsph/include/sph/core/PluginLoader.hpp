#pragma once
// Loads plugin libraries named in `libs (...)` (system/controlDict) or `-libs` before any model is
// built. Search order for a relative name: the case folder, each folder of $SPH_PLUGIN_PATH, the
// folder holding libsph itself (the build tree's lib/), the installed plugin folder. dlopen with
// RTLD_NOW | RTLD_LOCAL, never dlclose. A library that cannot be opened, registers nothing, or
// registers a key that already exists is an error that lists what was tried.
#include "sph/core/Export.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sph {

struct LoadedPlugin {
    std::string name;     // as written in libs (...)
    std::string path;     // the file that was opened
    std::string context;  // where it was asked for, e.g. "system/controlDict line 5"
    std::size_t models = 0;
};

class SPH_EXPORT PluginLoader {
public:
    // Loads each library (already loaded ones are skipped); `context` names the entry for errors.
    static void load(const std::vector<std::string>& names, const std::filesystem::path& caseDir,
                     const std::string& context);
    static const std::vector<LoadedPlugin>& loaded();
    static std::vector<std::filesystem::path> searchPath(const std::filesystem::path& caseDir);
};

} // namespace sph
