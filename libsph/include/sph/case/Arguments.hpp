#pragma once
// The command line shared by every application (Boost.Program_options, single-dash long options
// as in OpenFOAM):
//   -case DIR                     case folder (default .)
//   -set FILE:ENTRY=VALUE         override a dictionary entry (repeatable), e.g.
//                                 -set system/controlDict:endTime=0.1
//                                 -set system/sphSchemes:correction/type=kgf
//   -libs '(libA.so libB.so)'     plugin libraries to load before anything is built
//   -list FAMILY                  print every registered model of a family (kernels, ...)
//   -threads N                    OpenMP threads (default: OMP_NUM_THREADS, else all cores)
//   -help, -version
// Applications may declare extra options (flags or options with one value).
#include "sph/core/Export.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sph {

struct Override {
    std::string file;  // relative to the case, e.g. "system/controlDict"
    std::string entry; // '/'-separated path
    std::string value; // dictionary syntax
};

class SPH_EXPORT Arguments {
public:
    Arguments(std::string application, std::string summary);

    // Extra options of one application. A flag takes no value.
    void addFlag(const std::string& name, const std::string& help);
    void addOption(const std::string& name, const std::string& valueName, const std::string& help);

    // Parses argv. Throws sph::Error on bad options (naming the option and the valid ones).
    void parse(int argc, const char* const* argv);

    const std::string& application() const { return application_; }
    const std::filesystem::path& casePath() const { return case_; }
    const std::vector<Override>& overrides() const { return overrides_; }
    const std::vector<std::string>& libs() const { return libs_; }
    const std::string& list() const { return list_; }
    int threads() const { return threads_; } // -threads N; 0 when not given (OpenMP's default)
    bool parallel() const { return parallel_; } // -parallel: under mpirun, one subdomain a process
    bool help() const { return help_; }
    bool version() const { return version_; }
    bool has(const std::string& name) const { return values_.count(name) != 0; }
    std::string value(const std::string& name, const std::string& deflt = {}) const;
    std::string usage() const;

    static Override parseOverride(const std::string& text); // FILE:ENTRY=VALUE
    static int parseThreads(const std::string& text);        // 1 to maxThreads
    static constexpr int maxThreads = 1024;

private:
    struct Extra {
        std::string name, valueName, help;
        bool flag;
    };
    std::string application_, summary_;
    std::vector<Extra> extras_;
    std::filesystem::path case_ = ".";
    std::vector<Override> overrides_;
    std::vector<std::string> libs_;
    std::string list_;
    int threads_ = 0;
    bool help_ = false, version_ = false, parallel_ = false;
    std::map<std::string, std::string> values_;
};

} // namespace sph
