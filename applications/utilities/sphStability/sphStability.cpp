// sphStability: stability maps. Runs a flow case (damBreakFoam, dropletSolver) over the grid of
// settings that <case>/system/stabilityDict lists (corrections x CFL numbers x initial disorders x
// resolutions x kernels), each run an independent process in its own copy of the case under
// postProcessing/sphStability/runs/, up to `jobs` at a time, and writes
// postProcessing/sphStability/stability.csv: one row per run with its outcome (stable,
// guardStop, particleLoss, energyGrowth, crash; see StabilityRun.hpp), the time it reached, its
// wall time and the case's accuracy metric. A crashed or killed child is a row, not the end of
// the map. etc/scripts/plotStability.py draws the maps (PNG) from the CSV.
//
// system/stabilityDict (see etc/caseDicts/stabilityDict):
//   application damBreakFoam;   corrections (none cspm kernelGradientCorrection fpm kgf);
//   cfl (0.1 0.25 0.5 1.0);     disorder (0);  dx (0.02);  kernels (cubicSpline);
//   endTime 0.6;  energyGrowth 0.05;  timeout 600;  jobs 0;  accuracy surgeFront;
//   reference "../../../etc/data/martinMoyce1952_front.csv";  correctionExtra "maxConditionNumber 20;";
//   set ("system/sphSolution:guards/density=(0.7 1.3)");  name sphStability;
#include "StabilityRun.hpp"

#include "sph/case/Application.hpp"
#include "sph/core/Error.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/kernels/Kernel.hpp"

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph::stability;

namespace {

template <class R>
void checkNames(const sph::Dictionary& d, const std::string& key, const std::vector<std::string>& names, R& registry,
                const std::string& what)
{
    for (const std::string& n : names) {
        if (!registry.contains(n)) d.error(key, "Unknown " + what + " '" + n + "'", registry.validChoices(n));
    }
}

} // namespace

int main(int argc, char** argv)
{
    sph::Arguments args("sphStability", "stability maps of a flow case over corrections, CFL, disorder, dx, kernels");
    return sph::runApplication(args, argc, argv, [&](sph::Case& c, const sph::Arguments&) {
        const sph::Dictionary& sd = c.dict("system/stabilityDict");
        Driver d;
        d.caseDir = fs::weakly_canonical(fs::absolute(c.root()));
        // Output directory postProcessing/<name>/ (default sphStability): a second map of the same
        // case (e.g. the long runs) does not overwrite the first.
        const std::string name = sd.getOrDefault<std::string>("name", "sphStability");
        const fs::path outDir = d.caseDir / "postProcessing" / name;
        d.runsDir = outDir / "runs";
        d.binDir = fs::read_symlink("/proc/self/exe").parent_path();
        d.application = sd.getOrDefault<std::string>("application", c.controlDict().get<std::string>("application"));
        if (!fs::exists(d.binDir / d.application)) {
            sd.error("application", "No application '" + d.application + "' next to sphStability in " + d.binDir.string());
        }
        const auto corrections = sd.get<std::vector<std::string>>("corrections");
        checkNames(sd, "corrections", corrections, sph::Correction::registry(), "correction");
        const auto cfls = sd.get<std::vector<double>>("cfl");
        const auto disorders = sd.getOrDefault<std::vector<double>>("disorder", {0.0});
        const auto dxs = sd.getOrDefault<std::vector<double>>(
            "dx", {c.dict("system/particleDict").get<double>("dx")});
        const auto kernels = sd.getOrDefault<std::vector<std::string>>(
            "kernels", {c.dict("system/sphSchemes").subDict("kernel").get<std::string>("type")});
        checkNames(sd, "kernels", kernels, sph::Kernel::registry(), "kernel");
        for (double v : cfls) if (!(v > 0)) sd.error("cfl", "CFL numbers must be positive");
        for (double v : disorders) if (!(v >= 0 && v <= 0.4)) sd.error("disorder", "disorder (jitter) must be in [0, 0.4]");
        for (double v : dxs) if (!(v > 0)) sd.error("dx", "dx must be positive");
        if (corrections.empty() || cfls.empty()) sd.error("corrections", "The map needs corrections and cfl values");
        d.endTime = sd.getOrDefault<double>("endTime", c.controlDict().get<double>("endTime"));
        d.energyGrowth = sd.getOrDefault<double>("energyGrowth", 0.05);
        d.timeout = sd.getOrDefault<double>("timeout", 600.0);
        d.accuracy = sd.getChoice("accuracy", {"none", "surgeFront", "dropletShape"}, "none");
        if (d.accuracy == "surgeFront") {
            d.reference = d.caseDir / sd.get<std::string>("reference");
            if (!fs::exists(d.reference)) sd.error("reference", "No file " + d.reference.string());
        }
        d.correctionExtra = sd.getOrDefault<std::string>("correctionExtra", "");
        d.extraSets = sd.getOrDefault<std::vector<std::string>>("set", {});
        int jobs = sd.getOrDefault<int>("jobs", 0);
        if (jobs <= 0) jobs = int(std::max(1u, std::thread::hardware_concurrency()));
        sd.checkUnknownKeys({});

        std::vector<RunSettings> grid;
        for (const auto& k : kernels)
            for (double dx : dxs)
                for (double dis : disorders)
                    for (const auto& corr : corrections)
                        for (double cfl : cfls) grid.push_back({corr, k, cfl, dis, dx});
        std::cout << "sphStability: " << grid.size() << " runs of " << d.application << " to t = " << d.endTime
                  << ", " << jobs << " at a time, in " << d.runsDir.string() << "\n";
        fs::create_directories(d.runsDir);

        std::vector<RunResult> results;
        std::map<int, std::pair<RunSettings, Child>> running;
        std::size_t next = 0;
        auto report = [&](const RunResult& r) {
            results.push_back(r);
            std::printf("  %-45s %-12s %-10s t %-9.4g %6.1f s%s\n", r.settings.label().c_str(), r.outcome.c_str(),
                        r.detail.substr(0, 10).c_str(), r.timeReached, r.wallSeconds,
                        r.accuracy >= 0 ? ("  accuracy " + std::to_string(r.accuracy)).c_str() : "");
            std::fflush(stdout);
        };
        while (next < grid.size() || !running.empty()) {
            while (next < grid.size() && int(running.size()) < jobs) {
                RunResult failed;
                const Child child = startRun(d, grid[next], failed);
                if (child.pid > 0) running[child.pid] = {grid[next], child};
                else report(failed);
                ++next;
            }
            int status = 0;
            const int pid = waitpid(-1, &status, WNOHANG);
            if (pid > 0 && running.count(pid)) {
                const auto [s, child] = running[pid];
                running.erase(pid);
                report(finishRun(d, s, status, false, now() - child.started));
                continue;
            }
            for (auto it = running.begin(); it != running.end();) { // the time limit
                if (now() - it->second.second.started > d.timeout) {
                    kill(it->first, SIGKILL);
                    waitpid(it->first, &status, 0);
                    report(finishRun(d, it->second.first, status, true, now() - it->second.second.started));
                    it = running.erase(it);
                } else {
                    ++it;
                }
            }
            usleep(20000);
        }

        const fs::path csv = outDir / "stability.csv";
        std::ofstream out(csv);
        out << "correction,kernel,cfl,disorder,dx,outcome,detail,timeReached,endTime,wallSeconds,accuracy,accuracyMetric\n";
        for (const RunResult& r : results) {
            const RunSettings& s = r.settings;
            out << s.correction << "," << s.kernel << "," << s.cfl << "," << s.disorder << "," << s.dx << "," << r.outcome
                << "," << r.detail << "," << r.timeReached << "," << d.endTime << "," << r.wallSeconds << ","
                << (r.accuracy >= 0 ? std::to_string(r.accuracy) : "") << "," << d.accuracy << "\n";
        }
        std::cout << "wrote " << csv.string() << " (plot: etc/scripts/plotStability.py " << csv.string() << ")\n";
        return 0;
    });
}
