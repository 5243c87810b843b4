// Plugin loading with dlopen (see PluginLoader.hpp for the search order and the checks).
#include "sph/core/PluginLoader.hpp"

#include "sph/core/BuildInfo.hpp"
#include "sph/core/Error.hpp"
#include "sph/core/Registry.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <sstream>

namespace sph {

namespace {

std::vector<LoadedPlugin>& loadedList()
{
    static std::vector<LoadedPlugin> list;
    return list;
}

std::filesystem::path libsphDir()
{
    Dl_info info{};
    if (dladdr(reinterpret_cast<const void*>(&libsphDir), &info) == 0 || !info.dli_fname) return {};
    return std::filesystem::path(info.dli_fname).parent_path();
}

} // namespace

const std::vector<LoadedPlugin>& PluginLoader::loaded() { return loadedList(); }

std::vector<std::filesystem::path> PluginLoader::searchPath(const std::filesystem::path& caseDir)
{
    std::vector<std::filesystem::path> dirs{caseDir};
    if (const char* env = std::getenv("SPH_PLUGIN_PATH")) {
        std::stringstream ss(env);
        std::string d;
        while (std::getline(ss, d, ':')) {
            if (!d.empty()) dirs.emplace_back(d);
        }
    }
    const auto own = libsphDir();
    if (!own.empty()) dirs.push_back(own);
    dirs.emplace_back(buildInfo::pluginInstallDir);
    return dirs;
}

void PluginLoader::load(const std::vector<std::string>& names, const std::filesystem::path& caseDir,
                        const std::string& context)
{
    namespace fs = std::filesystem;
    for (const std::string& name : names) {
        std::vector<fs::path> candidates;
        if (fs::path(name).is_absolute()) {
            candidates.emplace_back(name);
        } else {
            for (const auto& d : searchPath(caseDir)) candidates.push_back(d / name);
        }
        std::string tried;
        bool done = false;
        for (const auto& c : candidates) {
            std::error_code ec;
            if (!fs::exists(c, ec)) {
                tried += "\n    " + c.string() + ": no such file";
                continue;
            }
            const std::string path = fs::weakly_canonical(c, ec).string();
            for (const auto& p : loadedList()) {
                if (p.path == path) done = true;
            }
            if (done) break;
            const std::size_t modelsBefore = RegistryBase::totalModels();
            const std::size_t diagnosticsBefore = RegistryBase::diagnostics().size();
            void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!handle) {
                const char* why = dlerror();
                tried += "\n    " + path + ": " + (why ? why : "dlopen failed");
                continue;
            }
            const auto& diag = RegistryBase::diagnostics();
            if (diag.size() > diagnosticsBefore) {
                std::string msg = "Plugin '" + name + "' (" + context + ", " + path + ") registers a model twice:";
                for (std::size_t i = diagnosticsBefore; i < diag.size(); ++i) msg += "\n    " + diag[i];
                throw Error(msg);
            }
            const std::size_t added = RegistryBase::totalModels() - modelsBefore;
            if (added == 0) {
                throw Error("Plugin '" + name + "' (" + context + ", " + path
                            + ") registers nothing: it defines no sph::Register<...> line, or it was "
                              "built against another copy of libsph");
            }
            loadedList().push_back({name, path, context, added});
            done = true;
            break;
        }
        if (!done) {
            throw Error("Cannot load plugin '" + name + "' (" + context + "); tried:" + tried);
        }
    }
}

} // namespace sph
