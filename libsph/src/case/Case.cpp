// Case folder: dictionaries with -set overrides, plugin libraries, time directories, case checks.
#include "sph/case/Case.hpp"

#include "sph/core/Error.hpp"
#include "sph/core/PluginLoader.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>

namespace sph {

namespace fs = std::filesystem;

Case::Case(const Arguments& args) : Case(args.casePath(), args.overrides())
{
    loadLibs(args.libs());
}

Case::Case(fs::path root, std::vector<Override> overrides)
    : root_(std::move(root)), overrides_(std::move(overrides))
{
    if (!fs::is_directory(root_)) {
        throw Error("Case folder " + root_.string() + " does not exist (given with -case)");
    }
    for (const Override& o : overrides_) {
        if (!has(o.file)) {
            throw Error("-set " + o.file + ":" + o.entry + "=" + o.value + ": the case has no file "
                        + o.file + " (looked for " + path(o.file).string() + ")");
        }
    }
}

bool Case::has(const std::string& relative) const { return fs::is_regular_file(path(relative)); }

const Dictionary& Case::dict(const std::string& relative)
{
    const auto it = cache_.find(relative);
    if (it != cache_.end()) return it->second;
    Dictionary d = Dictionary::read(path(relative), relative);
    for (const Override& o : overrides_) {
        if (o.file == relative) d.set(o.entry, o.value, {"command line -set " + o.file + ":" + o.entry, 0});
    }
    return cache_.emplace(relative, std::move(d)).first->second;
}

void Case::loadLibs(const std::vector<std::string>& extra)
{
    if (!extra.empty()) PluginLoader::load(extra, root_, "command line -libs");
    if (has("system/controlDict")) {
        const Dictionary& control = controlDict();
        if (const Entry* e = control.findEntry("libs")) {
            PluginLoader::load(control.get<std::vector<std::string>>("libs"), root_,
                               e->location.str() + ", entry 'libs'");
        }
    }
}

std::vector<std::string> Case::timeDirectories() const
{
    std::vector<std::pair<double, std::string>> times;
    for (const auto& entry : fs::directory_iterator(root_)) {
        if (!entry.is_directory()) continue;
        const std::string name = entry.path().filename().string();
        char* end = nullptr;
        const double t = std::strtod(name.c_str(), &end);
        if (!name.empty() && end && *end == '\0') times.emplace_back(t, name);
    }
    std::sort(times.begin(), times.end());
    std::vector<std::string> out;
    for (const auto& t : times) out.push_back(t.second);
    return out;
}

void Case::checkOverridesUsed() const
{
    for (const Override& o : overrides_) {
        if (!cache_.count(o.file)) {
            throw Error("-set " + o.file + ":" + o.entry + "=" + o.value + " was not used: this "
                        "application does not read " + o.file);
        }
    }
}

std::vector<std::pair<std::string, CaseCheck>>& caseChecks()
{
    static std::vector<std::pair<std::string, CaseCheck>> checks;
    return checks;
}

void addCaseCheck(const std::string& name, CaseCheck check)
{
    caseChecks().emplace_back(name, std::move(check));
}

void checkCase(Case& c, std::ostream& log)
{
    for (const char* folder : {"system", "constant"}) {
        const fs::path dir = c.path(folder);
        if (!fs::is_directory(dir)) continue;
        std::set<std::string> files;
        for (const auto& entry : fs::directory_iterator(dir)) {
            const std::string name = entry.path().filename().string();
            if (entry.is_regular_file() && name[0] != '.' && name.back() != '~') files.insert(name);
        }
        for (const std::string& name : files) {
            c.dict(std::string(folder) + "/" + name);
            log << "  read " << folder << "/" << name << "\n";
        }
    }
    for (const auto& [name, check] : caseChecks()) check(c, log);
}

} // namespace sph
