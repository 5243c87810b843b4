#pragma once
// A case folder (OpenFOAM layout): system/, constant/, time directories, postProcessing/.
// Dictionaries are read once, with the command line's -set overrides applied, and cached.
// Constructing a Case from Arguments loads the plugins of -libs and of `libs (...)` in
// system/controlDict, so that every model a case names can be built afterwards.
#include "sph/case/Arguments.hpp"
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace sph {

class SPH_EXPORT Case {
public:
    explicit Case(const Arguments& args);
    explicit Case(std::filesystem::path root, std::vector<Override> overrides = {});

    const std::filesystem::path& root() const { return root_; }
    std::filesystem::path path(const std::string& relative) const { return root_ / relative; }
    bool has(const std::string& relative) const;

    // "system/controlDict" etc.: read on first use, overrides applied; missing file = error.
    const Dictionary& dict(const std::string& relative);
    const Dictionary& controlDict() { return dict("system/controlDict"); }

    // Loads `libs (...)` of system/controlDict (if the case has one) and `extra` (from -libs).
    void loadLibs(const std::vector<std::string>& extra = {});

    // Time directories (names that parse as numbers), sorted by time.
    std::vector<std::string> timeDirectories() const;

    // Every -set must name a file of the case that was read; call at the end of a run.
    void checkOverridesUsed() const;

private:
    std::filesystem::path root_;
    std::vector<Override> overrides_;
    std::map<std::string, Dictionary> cache_;
};

// Checks run by `sphInfo -case` and by applications before they start: each builds the models one
// family selects in the case (e.g. the kernel of system/sphSchemes) so that errors show up front.
using CaseCheck = std::function<void(Case&, std::ostream& log)>;
SPH_EXPORT std::vector<std::pair<std::string, CaseCheck>>& caseChecks();
SPH_EXPORT void addCaseCheck(const std::string& name, CaseCheck check);
// Reads every dictionary under system/ and constant/ and runs every case check.
SPH_EXPORT void checkCase(Case& c, std::ostream& log);

} // namespace sph
