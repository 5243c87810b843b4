// Command-line parsing with Boost.Program_options (allow_long_disguise: -case as in OpenFOAM).
#include "sph/case/Arguments.hpp"

#include "sph/core/Dictionary.hpp"
#include "sph/core/Error.hpp"

#include <boost/program_options.hpp>

#include <charconv>
#include <sstream>

namespace po = boost::program_options;

namespace sph {

namespace {

po::options_description describe(const std::string& application,
                                 const std::vector<std::tuple<std::string, std::string, std::string, bool>>& extras)
{
    po::options_description d("Usage: " + application + " [options]");
    d.add_options()
        ("case", po::value<std::string>()->value_name("DIR"), "case folder (default: .)")
        ("set", po::value<std::vector<std::string>>()->composing()->value_name("FILE:ENTRY=VALUE"),
         "override a dictionary entry, e.g. -set system/controlDict:endTime=0.1 (repeatable)")
        ("libs", po::value<std::string>()->value_name("'(lib.so ...)'"),
         "plugin libraries to load before any model is built")
        ("list", po::value<std::string>()->value_name("FAMILY"),
         "list the registered models of a family (kernels, ...) with summary and origin")
        ("threads", po::value<std::string>()->value_name("N"),
         "OpenMP threads (default: OMP_NUM_THREADS, else all cores)")
        ("parallel", "run on the processes of mpirun (MPI; system/decomposeParDict)")
        ("help", "print this help and exit")
        ("version", "print the version and exit");
    for (const auto& [name, valueName, help, flag] : extras) {
        if (flag) d.add_options()(name.c_str(), help.c_str());
        else d.add_options()(name.c_str(), po::value<std::string>()->value_name(valueName), help.c_str());
    }
    return d;
}

} // namespace

Arguments::Arguments(std::string application, std::string summary)
    : application_(std::move(application)), summary_(std::move(summary))
{
}

void Arguments::addFlag(const std::string& name, const std::string& help)
{
    extras_.push_back({name, "", help, true});
}

void Arguments::addOption(const std::string& name, const std::string& valueName, const std::string& help)
{
    extras_.push_back({name, valueName, help, false});
}

std::string Arguments::value(const std::string& name, const std::string& deflt) const
{
    const auto it = values_.find(name);
    return it == values_.end() ? deflt : it->second;
}

Override Arguments::parseOverride(const std::string& text)
{
    const auto colon = text.find(':');
    const auto equal = text.find('=', colon == std::string::npos ? 0 : colon);
    if (colon == std::string::npos || equal == std::string::npos || colon == 0 || equal == colon + 1) {
        throw Error("Bad -set '" + text + "': expected FILE:ENTRY=VALUE, e.g. "
                    "-set system/controlDict:endTime=0.1");
    }
    return {text.substr(0, colon), text.substr(colon + 1, equal - colon - 1), text.substr(equal + 1)};
}

int Arguments::parseThreads(const std::string& text)
{
    // Read here rather than by Boost: its message would not say what a valid count is.
    int n = 0;
    const char* end = text.data() + text.size();
    const auto [stop, ec] = std::from_chars(text.data(), end, n);
    if (ec != std::errc() || stop != end || n < 1 || n > maxThreads) {
        throw Error("Bad -threads '" + text + "': expected a whole number of threads from 1 to "
                    + std::to_string(maxThreads) + ", e.g. -threads 2 (default: OMP_NUM_THREADS, "
                    "else all cores)");
    }
    return n;
}

std::string Arguments::usage() const
{
    std::vector<std::tuple<std::string, std::string, std::string, bool>> extras;
    for (const auto& e : extras_) extras.emplace_back(e.name, e.valueName, e.help, e.flag);
    std::ostringstream ss;
    ss << application_ << ": " << summary_ << "\n\n";
    // Boost prints "--case"; we accept and show the OpenFOAM spelling "-case".
    std::ostringstream opts;
    opts << describe(application_, extras);
    std::string s = opts.str();
    for (std::size_t p = s.find("--"); p != std::string::npos; p = s.find("--", p + 1)) s.erase(p, 1);
    ss << s;
    return ss.str();
}

void Arguments::parse(int argc, const char* const* argv)
{
    std::vector<std::tuple<std::string, std::string, std::string, bool>> extras;
    for (const auto& e : extras_) extras.emplace_back(e.name, e.valueName, e.help, e.flag);
    const auto desc = describe(application_, extras);
    po::variables_map vm;
    try {
        const auto style = po::command_line_style::unix_style | po::command_line_style::allow_long_disguise;
        po::store(po::command_line_parser(argc, argv).options(desc).style(style).run(), vm);
        po::notify(vm);
    } catch (const po::error& e) {
        std::string valid;
        for (const auto& o : desc.options()) valid += " -" + o->long_name();
        throw Error(application_ + ": " + e.what() + "; valid options:" + valid + " (see -help)");
    }
    if (vm.count("case")) case_ = vm["case"].as<std::string>();
    if (vm.count("set")) {
        for (const auto& s : vm["set"].as<std::vector<std::string>>()) overrides_.push_back(parseOverride(s));
    }
    if (vm.count("libs")) {
        // Same syntax as in controlDict: a list "(a.so b.so)" or a single name.
        std::string text = vm["libs"].as<std::string>();
        if (text.find('(') == std::string::npos) text = "(" + text + ")";
        const Dictionary d = Dictionary::parse("libs " + text + ";", "command line -libs");
        libs_ = d.get<std::vector<std::string>>("libs");
    }
    if (vm.count("list")) list_ = vm["list"].as<std::string>();
    if (vm.count("threads")) threads_ = parseThreads(vm["threads"].as<std::string>());
    parallel_ = vm.count("parallel") != 0;
    help_ = vm.count("help") != 0;
    version_ = vm.count("version") != 0;
    for (const auto& e : extras_) {
        if (vm.count(e.name)) values_[e.name] = e.flag ? "true" : vm[e.name].as<std::string>();
    }
}

} // namespace sph
