// One run of a stability map: set-up, child processes and classification (StabilityRun.hpp).
#include "StabilityRun.hpp"

#include "sph/case/Case.hpp"
#include "sph/core/Error.hpp"
#include "sph/io/ParticleIO.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <limits>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace sph::stability {

namespace {

std::string num(double x)
{
    std::ostringstream s;
    s << x;
    return s.str();
}

// Starts `exe args...` with stdout and stderr into `log` and one OpenMP thread: the map's runs
// are independent processes, run side by side up to the core count.
int spawn(const fs::path& exe, const std::vector<std::string>& args, const fs::path& log)
{
    const pid_t pid = fork();
    if (pid != 0) return int(pid);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
    }
    setenv("OMP_NUM_THREADS", "1", 1);
    std::vector<std::string> all{exe.string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
}

std::string readText(const fs::path& p)
{
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Rows of a whitespace-separated .dat file (comment lines start with #).
std::vector<std::vector<double>> readDat(const fs::path& p)
{
    std::vector<std::vector<double>> rows;
    std::ifstream in(p);
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream s(line);
        std::vector<double> row;
        for (std::string v; s >> v;) row.push_back(std::strtod(v.c_str(), nullptr));
        if (!row.empty()) rows.push_back(row);
    }
    return rows;
}

// Mean |Z(T_k) - Z_k| / Z_k over the reference points with T_k in [0.4, 3.3] (the issue's
// metric, etc/scripts/frontError.py), or -1 if the run did not reach T = 3.3.
double frontError(const fs::path& front, const fs::path& reference)
{
    std::vector<std::pair<double, double>> sim, ref;
    for (const auto& r : readDat(front)) {
        if (r.size() >= 4 && std::isfinite(r[3])) sim.emplace_back(r[2], r[3]);
    }
    std::ifstream in(reference);
    for (std::string line; std::getline(in, line);) {
        double T, Z;
        char comma;
        std::istringstream s(line);
        if (line.empty() || line[0] == '#' || !(s >> T >> comma >> Z)) continue; // header, comments
        ref.emplace_back(T, Z);
    }
    if (sim.empty() || ref.empty() || sim.back().first < 3.3) return -1;
    double sum = 0;
    int n = 0;
    for (const auto& [T, Z] : ref) {
        if (T < 0.4 || T > 3.3) continue;
        for (std::size_t k = 1; k < sim.size(); ++k) {
            if (sim[k - 1].first <= T && T <= sim[k].first) {
                const double w = sim[k].first > sim[k - 1].first ? (T - sim[k - 1].first) / (sim[k].first - sim[k - 1].first) : 0;
                sum += std::abs(sim[k - 1].second + w * (sim[k].second - sim[k - 1].second) - Z) / Z;
                ++n;
                break;
            }
        }
    }
    return n ? sum / n : -1;
}

// |meanCurvature * equivalentRadius - 1| at the last row of dropletShape.dat.
double curvatureError(const fs::path& shape)
{
    const auto rows = readDat(shape);
    if (rows.empty() || rows.back().size() < 8) return -1;
    return std::abs(rows.back()[2] * rows.back()[7] - 1.0);
}

// Fluid particles of the run's last output outside every wall box of its particleDict by more
// than dx/2, i.e. beyond the centres of the first wall layer (through a wall; walls are
// `type box` with inner faces min and max), or -1 if it cannot be told.
template <int Dim>
int throughWalls(Case& run, double dx)
{
    std::vector<std::pair<Vec<Dim>, Vec<Dim>>> boxes;
    const Dictionary& pd = run.dict("system/particleDict");
    if (!pd.found("walls")) return -1;
    for (const Dictionary* w : pd.dictList("walls")) {
        if (w->getOrDefault<std::string>("type", "box") != "box") continue;
        boxes.emplace_back(w->get<Vec<Dim>>("min"), w->get<Vec<Dim>>("max"));
    }
    const auto times = run.timeDirectories();
    if (boxes.empty() || times.empty()) return -1;
    ParticleSet<Dim> fluid;
    readVtp(run.path(times.back() + "/fluid.vtp"), fluid);
    int outside = 0;
    for (const Vec<Dim>& x : fluid.position) {
        bool inside = false;
        for (const auto& [lo, hi] : boxes) {
            inside = inside || ((x - lo).minCoeff() >= -0.5 * dx && (hi - x).minCoeff() >= -0.5 * dx);
        }
        outside += inside ? 0 : 1;
    }
    return outside;
}

int throughWalls(const fs::path& dir, double dx)
{
    try {
        Case run(dir);
        const int dim = run.dict("system/particleDict").getOrDefault<int>("dimension", 2);
        return dim == 3 ? throughWalls<3>(run, dx) : dim == 1 ? throughWalls<1>(run, dx) : throughWalls<2>(run, dx);
    } catch (const Error&) {
        return -1;
    }
}

} // namespace

double now()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string RunSettings::label() const
{
    return correction + "_" + kernel + "_cfl" + num(cfl) + "_jitter" + num(disorder) + "_dx" + num(dx);
}

Child startRun(const Driver& d, const RunSettings& s, RunResult& failed)
{
    const fs::path dir = d.runsDir / s.label();
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const char* sub : {"system", "constant"}) {
        if (fs::exists(d.caseDir / sub)) fs::copy(d.caseDir / sub, dir / sub, fs::copy_options::recursive);
    }
    const std::vector<std::string> common{"-case", dir.string(), "-set", "system/particleDict:dx=" + num(s.dx)};
    std::vector<std::string> gen = common;
    if (s.disorder > 0) gen.insert(gen.end(), {"-set", "system/particleDict:fluid/jitter=" + num(s.disorder)});
    const double t0 = now();
    const int g = spawn(d.binDir / "generateParticles", gen, dir / "log.generateParticles");
    int status = 0;
    waitpid(g, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        failed = finishRun(d, s, status, false, now() - t0);
        failed.outcome = "crash";
        failed.detail = "generateParticles failed (see " + s.label() + "/log.generateParticles)";
        return {};
    }
    const std::string correction = s.correction == "none" ? "{ type none; }"
                                                          : "{ type " + s.correction + "; " + d.correctionExtra + " }";
    std::vector<std::string> run = common;
    run.insert(run.end(), {"-set", "system/sphSchemes:correction=" + correction,
                           "-set", "system/sphSchemes:kernel/type=" + s.kernel,
                           "-set", "system/sphSolution:timeStep/cfl=" + num(s.cfl),
                           "-set", "system/controlDict:endTime=" + num(d.endTime)});
    // Plain SPH provides no corrected pressure gradient or divergence (an error): its runs
    // correct nothing, whatever the case's correctedTerms (an empty list suits every density
    // diffusion; the Riemann one rejects densityGradient).
    if (s.correction == "none") run.insert(run.end(), {"-set", "system/sphSchemes:correctedTerms=()"});
    for (const std::string& e : d.extraSets) run.insert(run.end(), {"-set", e});
    return {spawn(d.binDir / d.application, run, dir / ("log." + d.application)), now()};
}

RunResult finishRun(const Driver& d, const RunSettings& s, int status, bool timedOut, double seconds)
{
    const fs::path dir = d.runsDir / s.label();
    RunResult r{s, "crash", "", 0.0, seconds, -1};
    const std::string log = readText(dir / ("log." + d.application));
    // The last logged time, or the start of the step a guard rejected.
    std::size_t at = log.rfind("Time = ");
    if (at != std::string::npos) r.timeReached = std::strtod(log.c_str() + at + 7, nullptr);
    if ((at = log.find("in the step from time ")) != std::string::npos) {
        r.timeReached = std::strtod(log.c_str() + at + 22, nullptr);
    }
    const std::size_t fatal = log.find("FATAL ERROR");
    const std::size_t colon = fatal == std::string::npos ? fatal : log.find(':', fatal);
    const std::string message = colon == std::string::npos ? "" : log.substr(colon + 1, 400);
    auto firstLine = [](const std::string& m) {
        const std::size_t start = m.find_first_not_of(" \n");
        std::string line = start == std::string::npos ? "" : m.substr(start, m.find('\n', start) - start);
        std::replace(line.begin(), line.end(), '\n', ' ');
        std::replace(line.begin(), line.end(), ',', ';');
        return line.substr(0, 160);
    };

    if (timedOut) {
        r.detail = "time limit " + num(d.timeout) + " s";
    } else if (WIFSIGNALED(status)) {
        r.detail = "signal " + std::to_string(WTERMSIG(status));
    } else if (WEXITSTATUS(status) == 1 && message.find("Stability guard") != std::string::npos) {
        if (message.find("left the domain") != std::string::npos) {
            r.outcome = "particleLoss";
            r.detail = "domain"; // the domain guard
        } else {
            r.outcome = "guardStop";
            r.detail = message.find("density") != std::string::npos      ? "density"
                       : message.find("non-finite") != std::string::npos ? "nonFinite"
                       : message.find("time step") != std::string::npos  ? "timeStep"
                                                                         : "guard";
        }
    } else if (WEXITSTATUS(status) != 0) {
        r.detail = firstLine(message.empty() ? "exit " + std::to_string(WEXITSTATUS(status)) : message);
    } else {
        r.outcome = "stable";
        // Energy growth: the total energy at the end above (1 + energyGrowth) times its largest
        // value over the first quarter of the run (the dam break starts at its largest energy;
        // the droplet's kinetic energy peaks early, then decays).
        const auto e = readDat(dir / "postProcessing" / "energy" / "0" / "energy.dat");
        if (!e.empty() && e.back().size() >= 4) {
            const double t0 = e.front()[0], t1 = e.back()[0];
            double early = -std::numeric_limits<double>::infinity();
            for (const auto& row : e) {
                if (row[0] <= t0 + 0.25 * (t1 - t0)) early = std::max(early, row[3]);
            }
            const double end = e.back()[3];
            if (end > early + d.energyGrowth * std::abs(early)) {
                r.outcome = "energyGrowth";
                r.detail = "total energy " + num(end) + " vs " + num(early);
            }
        }
        // Wall penetration: fluid beyond the first wall layer at the end.
        if (const int n = throughWalls(dir, s.dx); n > 0) {
            r.outcome = "particleLoss";
            r.detail = std::to_string(n) + " through the walls";
        }
    }
    if (d.accuracy == "surgeFront") {
        r.accuracy = frontError(dir / "postProcessing" / "surgeFront" / "0" / "surgeFront.dat", d.reference);
    } else if (d.accuracy == "dropletShape") {
        r.accuracy = curvatureError(dir / "postProcessing" / "dropletShape" / "0" / "dropletShape.dat");
    }
    return r;
}

} // namespace sph::stability
