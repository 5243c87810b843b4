// The shared main of the applications (see Application.hpp).
#include "sph/case/Application.hpp"

#include "sph/core/BuildInfo.hpp"
#include "sph/core/Error.hpp"
#include "sph/core/Registry.hpp"
#include "sph/core/ThreadAdapter.hpp"
#include "sph/parallel/Communicator.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>

#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

namespace {

// How OpenMP threads wait for work between parallel regions. libgomp's default spins for up
// to 300000 iterations first, which burns the time slice of a partner thread the system has
// descheduled (a busy machine, more threads than free cores). libsph asks for 300 spins (a few us),
// then sleep. On the 2-core test machine (dam break, dx 0.01, 2 threads) next to one busy process
// that is as fast as passive waiting, where spinning or libgomp's default is 7 to 13 times
// slower; on a quiet machine it costs 7% against spinning (passive waiting: 18%; 1000 spins: 0%
// there, but 13% more than passive next to the busy process). libgomp reads GOMP_SPINCOUNT only
// when it is loaded, so it cannot be set from main(): the process sets it and re-executes itself
// once. SPH_WAIT_POLICY marks the re-executed process (and its children) with the count libsph
// set, so the re-execution never repeats.
constexpr const char* spinCount = "300";
constexpr const char* waitPolicyMarker = "SPH_WAIT_POLICY";

// Whether argv is this process's own command line: only then is re-executing with it the same
// program run again (not, say, a test calling runApplication with an argv of its own).
bool isOwnCommandLine(int argc, const char* const* argv)
{
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    const std::string actual{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::string expected;
    for (int i = 0; i < argc; ++i) expected += std::string(argv[i]) + '\0';
    return !actual.empty() && actual == expected;
}

// Sets the wait policy unless the user chose one, re-executing the program to apply it; returns
// the policy in effect as the header states it. A failed exec (no /proc, ...) runs on as is.
std::string applyWaitPolicy(int argc, const char* const* argv)
{
    if (!SPH_WITH_OPENMP) return "none (built without OpenMP)";
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    const char* spin = std::getenv("GOMP_SPINCOUNT"); // libgomp lets it decide over OMP_WAIT_POLICY
    const char* marker = std::getenv(waitPolicyMarker);
    if (spin && marker && std::string(spin) == marker) {
        return "spin " + std::string(spin) + ", then sleep (set by libsph; set OMP_WAIT_POLICY or "
               "GOMP_SPINCOUNT to override)";
    }
    if (spin) return "spin " + std::string(spin) + ", then sleep (GOMP_SPINCOUNT)";
    if (policy) return std::string(policy) + " (OMP_WAIT_POLICY)";
    const std::string fallback = "OpenMP's default (libgomp: spin 300000, then sleep)";
    if (marker || !isOwnCommandLine(argc, argv)) return fallback;
    setenv("GOMP_SPINCOUNT", spinCount, 1);
    setenv(waitPolicyMarker, spinCount, 1);
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) args.push_back(const_cast<char*>(argv[i]));
    args.push_back(nullptr);
    std::cout.flush();
    execv("/proc/self/exe", args.data());
    unsetenv("GOMP_SPINCOUNT");
    unsetenv(waitPolicyMarker);
    return fallback;
}

// Applies -threads; returns the thread count in effect as the header states it.
std::string applyThreads(const Arguments& args)
{
#ifdef _OPENMP
    if (args.threads() > 0) omp_set_num_threads(args.threads());
    // The run loop may use fewer threads while the cores are shared (ThreadAdapter.hpp), unless
    // the user fixed the count.
    const bool adaptive = args.threads() == 0 && !std::getenv("OMP_NUM_THREADS") && omp_get_max_threads() > 1;
    setAdaptiveThreads(adaptive);
    return std::to_string(omp_get_max_threads())
           + (adaptive ? " (a solver uses fewer while the cores are shared with other work; -threads N fixes the count)" : "");
#else
    if (args.threads() > 1) {
        return "1 (built without OpenMP; -threads " + std::to_string(args.threads()) + " ignored)";
    }
    return "1 (built without OpenMP)";
#endif
}

} // namespace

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
    const std::string policy = applyWaitPolicy(argc, argv);
    // -parallel: MPI for the rest of the run (an error naming how to build with MPI if libsph
    // has none); the master alone writes the log. The session outlives the try block: an error
    // on some processes only must end the run with MPI_Abort (their MPI_Finalize would wait for
    // the others forever), after saying which process failed and why, as OpenFOAM's [rank] does.
    std::unique_ptr<MpiSession> mpi;
    auto fatal = [&](const std::string& what, int rc) {
        std::cout.flush();
        const Communicator& world = Communicator::world();
        const std::string who = world.size() > 1 ? "[process " + std::to_string(world.rank()) + "] " : "";
        std::cerr << "\n" << who << "--> " << args.application() << " FATAL ERROR" << what << "\n" << std::endl;
        if (world.size() > 1) MpiSession::abort(rc);
        return rc;
    };
    try {
        args.parse(argc, argv);
        const std::string threads = applyThreads(args);
        if (args.help()) {
            std::cout << args.usage();
            return 0;
        }
        if (args.version()) {
            std::cout << args.application() << " (libsph " << buildInfo::version << ")\n";
            return 0;
        }
        if (args.parallel()) {
            int ac = argc;
            char** av = const_cast<char**>(argv);
            mpi = std::make_unique<MpiSession>(ac, av);
            if (!Communicator::world().master() && !std::freopen("/dev/null", "w", stdout)) {
                throw Error("-parallel: cannot silence the log of process " + std::to_string(Communicator::world().rank()));
            }
        }
        Case c(args);
        if (!args.list().empty()) {
            listModels(args.list(), std::cout);
            return 0;
        }
        std::cout << args.application() << " (libsph " << buildInfo::version << ")\n"
                  << "threads   : " << threads << "\n"
                  << (mpi ? "processes : " + std::to_string(Communicator::world().size()) + " (-parallel)\n" : std::string())
                  << "waitPolicy: " << policy << "\n\n";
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
        return fatal(std::string(":\n") + e.what(), 1);
    } catch (const std::exception& e) {
        return fatal(std::string(" (unexpected): ") + e.what(), 2);
    }
}

} // namespace sph
