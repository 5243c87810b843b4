// Memory estimates and the available memory (see MemoryEstimate.hpp).
#include "sph/core/MemoryEstimate.hpp"
#include "sph/io/ParallelIO.hpp"

#include "sph/case/Case.hpp"
#include "sph/core/Dictionary.hpp"
#include "sph/core/Error.hpp"
#include "sph/kernels/Kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace sph {

namespace {

// Peak RSS = fixed + N (perParticle + perNeighbour n): upper envelopes of the runs of
// benchmarks/memory.csv (etc/scripts/benchmarkMemory.py, 2026-12-17; the 2D dam break at dx
// 0.005-0.00125, up to 342k particles, and a 3D tank at dx 0.02-0.01, up to 54k, each with 21
// and 45 (2D), 81 and 251 (3D) lattice neighbours, correction none and fpm). Measured at the
// largest sizes: 2D 1850 / 2030 B a particle (none / fpm, 21 neighbours), 3210 / 3390 (45);
// 3D 4510 / 4740 (81), 15770 / 12640 (251). A correction adds its weights per pair and its
// matrices per particle; 1D uses the 2D constants (an upper bound: smaller vectors).
struct Model {
    Real fixed, perParticle, perNeighbour;
};
constexpr Model solverModel[2][2] = {
    // none, corrected
    {{25e6, 670, 57}, {25e6, 850, 57}},  // 2D
    {{25e6, 100, 64}, {25e6, 300, 64}},  // 3D
};
// pairData recomputed: the Verlet list is what is left per neighbour. Upper envelopes of the
// same runs (2026-12-17, commit ec60f28; least-squares fits 2D 407/487 B + 6.6 B a neighbour,
// 3D 263/377 + 5.0); measured at the largest sizes 2D 601 / 680 B a particle (none / fpm, 21
// neighbours), 760 / 839 (45); 3D 992 / 1100 (81, 54k particles), 1872 / 1981 (251); and
// 900 B at 1.2e6 3D particles with fpm (81), the issue-#15 check.
constexpr Model recomputedModel[2][2] = {
    {{25e6, 420, 7}, {25e6, 500, 7}},  // 2D
    {{25e6, 280, 6}, {25e6, 400, 6}},  // 3D
};
constexpr Model generatorModel[2] = {{20e6, 220, 0}, {20e6, 220, 0}}; // 2D, 3D
// The peak jumps with the doubling of the growing neighbour lists: a margin on the large side.
constexpr Real margin = 1.1;

const Model& pick(const Model (&m)[2], int dimension) { return m[dimension >= 3 ? 1 : 0]; }

Real bytesOf(const Model& m, Real particles, Real neighbours)
{
    return margin * (m.fixed + particles * (m.perParticle + m.perNeighbour * neighbours));
}

std::string bytesStr(Real b)
{
    char buf[32];
    if (b >= 1e12) std::snprintf(buf, sizeof buf, "%.3g TB", b / 1e12);
    else if (b >= 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
    else std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
    return buf;
}

std::string num(Real x)
{
    std::ostringstream s;
    s.precision(3);
    s << x;
    return s.str();
}

// x rounded up to two significant digits: a dx to type.
Real roundUp2(Real x)
{
    const Real scale = std::pow(10.0, std::floor(std::log10(x)) - 1);
    return std::ceil(x / scale * (1 - 1e-12)) * scale;
}

} // namespace

Real generatorBytes(int dimension, Real particles)
{
    return bytesOf(pick(generatorModel, dimension), particles, 0);
}

Real solverBytes(int dimension, Real particles, Real neighbours, bool corrected, bool recomputed)
{
    const auto& model = recomputed ? recomputedModel : solverModel;
    return bytesOf(model[dimension >= 3 ? 1 : 0][corrected ? 1 : 0], particles, neighbours);
}

Real solverBytes(int dimension, Real particles, const Dictionary& sphSchemes, bool recomputed)
{
    const auto kernel = Kernel::New(sphSchemes.subDict("kernel"), dimension);
    const Dictionary* correction = sphSchemes.findSubDict("correction");
    const bool corrected = correction && correction->getOrDefault<std::string>("type", "none") != "none";
    return solverBytes(dimension, particles,
                       latticeNeighbours(dimension, kernel->support() * kernel->hOverDx()), corrected, recomputed);
}

Real latticeNeighbours(int dimension, Real radiusOverDx)
{
    const long long r = static_cast<long long>(std::ceil(radiusOverDx));
    const Real r2 = radiusOverDx * radiusOverDx * (1 - 1e-12);
    long long n = 0;
    const long long rj = dimension > 1 ? r : 0, rk = dimension > 2 ? r : 0;
    for (long long i = -r; i <= r; ++i)
        for (long long j = -rj; j <= rj; ++j)
            for (long long k = -rk; k <= rk; ++k) n += Real(i * i + j * j + k * k) < r2;
    return Real(n);
}

std::optional<Real> availableMemory()
{
    std::ifstream in("/proc/meminfo");
    std::string key, unit;
    Real value = 0;
    while (in >> key >> value) {
        std::getline(in, unit);
        if (key == "MemAvailable:") return value * 1024; // kB
    }
    return std::nullopt;
}

std::string checkMemory(const MemoryNeed& need, std::optional<Real> available)
{
    if (!available || !(*available > 0)) return "";
    const std::string what = need.application + ": " + num(need.particles) + " particles (" + need.origin
                             + ") need about " + bytesStr(need.bytes)
                             + (need.purpose.empty() ? "" : " " + need.purpose);
    const std::string memory = bytesStr(*available) + " of memory available (MemAvailable, /proc/meminfo)";
    if (need.bytes > *available) {
        std::string hint = need.remedy;
        if (need.dx > 0) {
            // N ~ dx^-dim: the dx at which the need is 40% of what is available, below the warning.
            const Real dx = roundUp2(need.dx * std::pow(need.bytes / (0.4 * *available),
                                                         1.0 / std::max(need.dimension, 1)));
            hint += ", e.g. dx " + num(dx) + " (now " + num(need.dx) + "), which needs about 40% of it";
        }
        throw Error(what + ", more than the " + memory + "; " + hint
                    + " (doc/userGuide.md, memory)");
    }
    if (need.bytes > memoryWarningFraction * *available) {
        return "Warning: " + what + ", " + num(100 * need.bytes / *available) + "% of the " + memory
               + "; other programs may run short, and a larger dx would need less";
    }
    return "";
}

Real vtpParticleCount(const std::filesystem::path& file)
{
    // The XML header precedes the (appended or ASCII) data: its first kilobytes hold the count.
    std::ifstream in(file, std::ios::binary);
    std::string head(1 << 16, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    const std::string key = "NumberOfPoints=\"";
    const auto at = head.find(key);
    if (at == std::string::npos) return -1;
    char* end = nullptr;
    const char* start = head.c_str() + at + key.size();
    const double n = std::strtod(start, &end);
    return end != start && *end == '"' && n >= 0 ? n : -1;
}

bool checkRunMemory(Case& c, const std::string& application, const std::string& startDir, int dimension,
                    PairDataOptions options, std::optional<Real> available)
{
    // A parallel run's output: the pieces' counts summed.
    auto count = [&](const std::filesystem::path& file) -> Real {
        if (file.extension() != ".pvtp") return vtpParticleCount(file);
        Real n = 0;
        try {
            for (const auto& piece : pvtpPieces(file)) {
                const Real k = vtpParticleCount(piece);
                if (k < 0) return -1;
                n += k;
            }
        } catch (const Error&) {
            return -1; // readPvtp says what is wrong
        }
        return n;
    };
    const std::filesystem::path fluidFile = stateFile(c.path(startDir), "fluid");
    const std::filesystem::path wallFile = stateFile(c.path(startDir), "wall");
    const std::string fluid = startDir + "/" + fluidFile.filename().string();
    const std::string wall = startDir + "/" + wallFile.filename().string();
    const Real nFluid = c.has(fluid) ? count(fluidFile) : -1;
    if (nFluid < 0) return false; // readVtp says what is wrong with the file
    const bool walls = c.has(wall);
    const Real nWall = walls ? std::max<Real>(0, count(wallFile)) : 0;
    MemoryNeed need;
    need.application = application;
    need.origin = fluid + (walls ? " and " + wall : "");
    need.dimension = dimension;
    need.dx = c.dict("system/particleDict").getOrDefault<Real>("dx", 0);
    need.particles = nFluid + nWall;
    const Dictionary& schemes = c.dict("system/sphSchemes");
    const Real stored = solverBytes(dimension, need.particles, schemes, false);
    // Either: the stored pair data (the faster loops, benchmarks/pairData.csv) unless it would
    // crowd the machine's memory.
    const bool recompute = options == PairDataOptions::Recomputed
                           || (options == PairDataOptions::Either && available
                               && stored > memoryWarningFraction * *available);
    need.bytes = recompute ? solverBytes(dimension, need.particles, schemes, true) : stored;
    need.purpose = recompute ? "to run with the pair data recomputed" : "to run";
    need.remedy = "run generateParticles again with a larger dx";
    const std::string warning = checkMemory(need, available);
    if (!warning.empty()) std::cout << warning << std::endl;
    if (recompute && options == PairDataOptions::Either) {
        std::cout << application << ": the pair loops recompute their pair data (system/sphSolution "
                  << "neighbourSearch pairData auto): stored, it would need about " << bytesStr(stored) << " of the "
                  << bytesStr(*available) << " available" << std::endl;
    }
    return recompute;
}

} // namespace sph
