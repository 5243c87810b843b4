// consistencyTest: the seed paper's consistency tests of the particle approximations
// (methods.md §2-3). For every distribution x hFactor x function x method it computes the
// correction's weights once, applies them to the function (value and gradient) and compares with
// the exact values. Output under postProcessing/consistencyTest/ (removed and rewritten by each
// run): <distribution>/h<hFactor>/<function>/<method>.csv and .vtp (per particle), for 1D sets
// <distribution>/exact/<function>.csv (the exact curve, finely sampled), summary.csv (one row
// per setup), convergence.csv (if a convergence study is given); a table in the log.
//
// system/controlDict     application, libs (plugin libraries, e.g. a correction of a user)
// system/sphSchemes      kernel { type; } (hOverDx is the default of hFactors), correction { type; }
//                        (the method when consistencyDict has no `methods`; always checked)
// system/consistencyDict
//   distributions { <name> { type uniform|geometric|jittered; dimension; ... } ... }
//   hFactors      (1.0 1.2);  h_i = hFactor dx_i, gather form W(x_i - x_j, h_i); V_i = dx_i^dim
//   functions     { <name> { type piecewiseConstant|piecewiseLinear|polynomial|sin; ... } ... }
//   methods       (none cspm fpm ...);  names of corrections (the registry's, plugins included)
//   corrections   { <method> { type ...; ... } }  optional dictionary of a method; a method
//                 without one is { type <method>; }
//   discontinuity { type plane; point (0.5); normal (1); }  the jump of the piecewise functions
//                 (point, normal: 1 to 3 numbers); also given to every correction that needs a
//                 `discontinuity` and has none of its own, with point and normal reduced to the
//                 distribution's dimension (type region: without them, and the particles get
//                 region 0 behind the plane, 1 in front; other types are the correction's)
//   convergence   { function <name>|{...}; hFactor (default the first of hFactors);
//                   methods (...) (default `methods`); resolutions (10 20 40);
//                   distributions { <name> { type uniform|jittered; ...without n } } }
// Everything is read and every model built before the first result is written, so bad input
// fails with the file, line and valid choices and leaves no output behind.
//
// Errors per particle: errF = |<f> - f|, errG = |<grad f> - grad f| (Euclidean); maxErr is the
// largest over the particles, l2Err the root mean square. `seconds` is the wall time of the pair
// data, the weights and the evaluation of this function (the neighbour search is shared).
#include "Distributions.hpp"
#include "TestFunctions.hpp"

#include "sph/case/Application.hpp"
#include "sph/case/TimeName.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/io/ParticleIO.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/NeighbourList.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace sph::consistency {

namespace fs = std::filesystem;

namespace {

const std::string dictName = "system/consistencyDict";

std::string fmt(const char* f, Real x)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}
// Full precision for data files (round trip of doubles).
std::string exact(Real x) { return fmt("%.17g", x); }

// ---- the case's discontinuity -------------------------------------------------------------------

struct Discontinuity {
    const Dictionary* dict = nullptr;
    const Entry* entry = nullptr;
    std::string type;
    Plane plane;
    std::set<std::string> readByCorrections; // keys the corrections asked for (key check)

    // The dictionary a correction gets for a `dim`-dimensional set: the case's entries, point and
    // normal restricted to the subspace x_d = 0 (d >= dim), none of them for type region.
    Entry forDimension(int dim, const std::string& parentPath) const
    {
        auto d = std::make_shared<Dictionary>(dict->fileName(), parentPath + "/discontinuity",
                                              entry->location);
        Vec3 n = plane.normal, p = plane.point;
        // n's part in the subspace, n' (fixed-size: GCC 12 warns through Eigen's AVX loads on a
        // run-time head() of a 3-vector).
        Vec3 inSubspace = Vec3::Zero();
        for (int k = 0; k < dim; ++k) inSubspace[k] = n[k];
        const Real nIn = inSubspace.norm();
        if (!(nIn > 0.0)) {
            dict->error("normal", "The discontinuity does not cut a " + std::to_string(dim)
                                      + "D distribution: its normal has no component in it");
        }
        if ((n - inSubspace).squaredNorm() > 0.0) {
            // The plane meets the subspace in n' . x' = n . p: its point nearest the origin.
            const Real s = n.dot(p) / (nIn * nIn);
            for (int k = 0; k < dim; ++k) p[k] = n[k] * s;
        }
        for (const auto& key : dict->keys()) {
            const Entry& e = *dict->findEntry(key);
            if (key == "point" || key == "normal") {
                if (type == "region") continue;
                const Vec3& v = key == "point" ? p : n;
                std::string text = "(";
                for (int a = 0; a < dim; ++a) text += (a ? " " : "") + exact(v[a]);
                d->set(key, text + ")", e.location);
            } else {
                d->add(e);
            }
        }
        Entry out;
        out.key = "discontinuity";
        out.location = entry->location;
        out.dict = d;
        return out;
    }
};

std::optional<Discontinuity> readDiscontinuity(const Dictionary& cd)
{
    const Dictionary* d = cd.findSubDict("discontinuity");
    if (!d) {
        if (cd.findEntry("discontinuity")) {
            cd.error("discontinuity", "discontinuity must be a dictionary { ... }");
        }
        return std::nullopt;
    }
    Discontinuity disc;
    disc.dict = d;
    disc.entry = cd.findEntry("discontinuity");
    disc.type = d->get<std::string>("type");
    disc.plane.point = readVec3(*d, "point");
    disc.plane.normal = readVec3(*d, "normal");
    if (!(disc.plane.normal.norm() > 0.0)) {
        d->error("normal", "The normal of the discontinuity is zero");
    }
    return disc;
}

// ---- methods: corrections built from the registry ----------------------------------------------

struct Method {
    std::string name;
    const Dictionary* userDict = nullptr; // corrections/<name> or sphSchemes/correction
    SourceLocation location;              // of the name (for a dictionary made from it)
};

struct BuiltCorrection {
    std::unique_ptr<Correction> model;
    bool cut = false; // reads the case's discontinuity
};

// Builds a method's correction for `dim`-dimensional sets with Correction::New. A model that
// needs a discontinuity and has none of its own gets the case's: it is built as given first, and
// only if that fails after the model asked for `discontinuity` is it built again with the case's
// added. So a model that merely accepts one is never cut behind the user's back.
BuiltCorrection buildCorrection(const Method& m, int dim, Discontinuity* disc)
{
    const auto base = [&]() {
        if (m.userDict) return *m.userDict;
        Dictionary d(dictName, "methods/" + m.name, m.location);
        d.set("type", m.name, m.location);
        return d;
    };
    BuiltCorrection out;
    Dictionary plain = base();
    const bool ownCut = plain.findEntry("discontinuity") != nullptr;
    try {
        out.model = Correction::New(plain);
        out.cut = ownCut;
        return out;
    } catch (const Error&) {
        if (ownCut || !disc || !plain.queriedKeys().count("discontinuity")) throw;
    }
    Dictionary offered = base();
    offered.add(disc->forDimension(dim, offered.path().empty() ? "correction" : offered.path()));
    out.model = Correction::New(offered);
    out.cut = true;
    const Dictionary& used = *offered.findEntry("discontinuity")->dict;
    disc->readByCorrections.insert(used.queriedKeys().begin(), used.queriedKeys().end());
    return out;
}

// ---- results ------------------------------------------------------------------------------------

struct ErrorStats {
    Real maxF = 0, maxG = 0, l2F = 0, l2G = 0;
};

// NaN-propagating maximum: a NaN approximation must show as NaN, not vanish.
void keepMax(Real& m, Real e)
{
    if (!(e <= m)) m = e;
}

struct SummaryRow {
    std::string distribution, function, method, file;
    Real hFactor;
    int dim;
    std::size_t particles, fallbacks;
    ErrorStats err;
    Real seconds;
};

struct ConvergenceRow {
    std::string distribution, method;
    Real resolution, dx;
    std::size_t particles, fallbacks;
    ErrorStats err;
    Real seconds;
};

using Clock = std::chrono::steady_clock;
Real secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<Real>(Clock::now() - t0).count();
}

// ---- the run ------------------------------------------------------------------------------------

struct Spec {
    std::string name;
    const Dictionary* dict;
    int dim;
};

struct NamedFunction {
    std::string name;
    std::unique_ptr<TestFunction> f;
};

struct Context {
    fs::path out;
    const Dictionary* kernelDict = nullptr;
    std::map<int, std::unique_ptr<Kernel>> kernels;
    std::vector<Method> methods;      // those of `methods`, then those only convergence uses
    std::size_t sweepMethods = 0;     // how many of them the sweep runs
    std::map<std::pair<std::size_t, int>, BuiltCorrection> corrections; // (method, dim)
    std::optional<Discontinuity> disc;
    std::vector<NamedFunction> functions;
    std::vector<SummaryRow> summary;

    const BuiltCorrection& correction(std::size_t method, int dim) const
    {
        return corrections.at({method, dim});
    }
};

template <int Dim>
Vec3 pad(const Vec<Dim>& x)
{
    Vec3 y = Vec3::Zero();
    y.head(Dim) = x;
    return y;
}

// Gather neighbours: j with |x_i - x_j| < support h_i (the list of the largest radius, cut per
// target so that every pair of the list has a non-zero kernel and the counts are the true ones).
template <int Dim>
NeighbourList gatherNeighbours(const Kernel& kernel, const std::vector<Vec<Dim>>& x,
                               const std::vector<Real>& h)
{
    Real hMax = 0.0;
    for (Real hi : h) hMax = std::max(hMax, hi);
    const NeighbourList all = findNeighbours<Dim>(x, kernel.radius(hMax));
    NeighbourList list;
    list.offsets.reserve(all.offsets.size());
    list.offsets.push_back(0);
    for (std::size_t i = 0; i < all.size(); ++i) {
        const Real r = kernel.radius(h[i]);
        for (std::int32_t j : all[i]) {
            if ((x[std::size_t(j)] - x[i]).norm() < r) list.neighbours.push_back(j);
        }
        list.offsets.push_back(Index(list.neighbours.size()));
    }
    return list;
}

// One correction applied to one particle set: its weights and the time they took.
template <int Dim>
struct Applied {
    Weights<Dim> w;
    Real seconds = 0.0;
};

template <int Dim>
Applied<Dim> applyCorrection(const Correction& corr, const Kernel& kernel,
                             const std::vector<Vec<Dim>>& x, const std::vector<Real>& V,
                             const std::vector<Real>& h, const std::vector<int>& region,
                             const NeighbourList& list)
{
    Applied<Dim> a;
    const auto t0 = Clock::now();
    PairData<Dim> pd;
    buildPairData<Dim>(kernel, x, V, h, list, PairSmoothing::Gather, corr.needsKernelGradient(), pd);
    if (!region.empty()) pd.region = region;
    corr.compute(pd, a.w);
    a.seconds = secondsSince(t0);
    return a;
}

template <int Dim>
struct Evaluation {
    std::vector<Real> f, fExact, errF, errG;
    std::vector<Vec<Dim>> g, gExact;
    ErrorStats err;
    Real seconds = 0.0;
};

template <int Dim>
Evaluation<Dim> evaluate(const TestFunction& fn, const std::vector<Vec<Dim>>& x,
                         const NeighbourList& list, const Weights<Dim>& w)
{
    const std::size_t n = x.size();
    Evaluation<Dim> e;
    e.fExact.resize(n);
    e.gExact.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        e.fExact[i] = fn.value(pad<Dim>(x[i]));
        e.gExact[i] = fn.gradient(pad<Dim>(x[i])).template head<Dim>();
    }
    // The field at the particles is the exact one: the test is of the approximation alone.
    const auto t0 = Clock::now();
    e.f.assign(n, 0.0);
    e.g.assign(n, Vec<Dim>::Zero());
    interpolate<Dim>(list, w, e.fExact, e.f);
    gradient<Dim>(list, w, e.fExact, e.g);
    e.seconds = secondsSince(t0);
    e.errF.resize(n);
    e.errG.resize(n);
    Real sumF = 0.0, sumG = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        e.errF[i] = std::abs(e.f[i] - e.fExact[i]);
        e.errG[i] = (e.g[i] - e.gExact[i]).norm();
        keepMax(e.err.maxF, e.errF[i]);
        keepMax(e.err.maxG, e.errG[i]);
        sumF += e.errF[i] * e.errF[i];
        sumG += e.errG[i] * e.errG[i];
    }
    e.err.l2F = std::sqrt(sumF / Real(n));
    e.err.l2G = std::sqrt(sumG / Real(n));
    return e;
}

// Columns: x [y [z]], f, f_exact, dfdx [dfdy [dfdz]], dfdx_exact ..., errF, errG,
// fallbackLevel, V, h.
template <int Dim>
void writeCsv(const fs::path& file, const Particles<Dim>& p, const std::vector<Real>& h,
              const Evaluation<Dim>& e, const std::vector<int>& level)
{
    const auto& x = p.x;
    static const char* axis[] = {"x", "y", "z"};
    std::ofstream out(file);
    if (!out) throw Error("Cannot write " + file.string());
    for (int a = 0; a < Dim; ++a) out << axis[a] << ",";
    out << "f,f_exact";
    for (int a = 0; a < Dim; ++a) out << ",df" << "d" << axis[a];
    for (int a = 0; a < Dim; ++a) out << ",df" << "d" << axis[a] << "_exact";
    out << ",errF,errG,fallbackLevel,V,h\n";
    for (std::size_t i = 0; i < x.size(); ++i) {
        for (int a = 0; a < Dim; ++a) out << exact(x[i][a]) << ",";
        out << exact(e.f[i]) << "," << exact(e.fExact[i]);
        for (int a = 0; a < Dim; ++a) out << "," << exact(e.g[i][a]);
        for (int a = 0; a < Dim; ++a) out << "," << exact(e.gExact[i][a]);
        out << "," << exact(e.errF[i]) << "," << exact(e.errG[i]) << "," << level[i] << ","
            << exact(p.V[i]) << "," << exact(h[i]) << "\n";
    }
    if (!out) throw Error("Cannot write " + file.string());
}

template <int Dim>
void writeParticles(const fs::path& file, const Particles<Dim>& p, const std::vector<Real>& h,
                    const std::vector<int>& region, const Evaluation<Dim>& e,
                    const std::vector<int>& level)
{
    ParticleSet<Dim> s("particles");
    s.resize(p.size());
    s.position = p.x;
    s.volume = p.V;
    s.mass = p.V;
    s.density.assign(p.size(), 1.0);
    s.h = h;
    s.scalar("f") = e.f;
    s.scalar("fExact") = e.fExact;
    s.scalar("errF") = e.errF;
    s.scalar("errG") = e.errG;
    s.vector("gradF") = e.g;
    s.vector("gradFExact") = e.gExact;
    s.integer("fallbackLevel") = level;
    if (!region.empty()) s.integer("region") = region;
    writeVtp<Dim>(file, s, 0.0);
}

template <int Dim>
std::vector<int> regions(const Context& ctx, const std::vector<Vec<Dim>>& x)
{
    std::vector<int> r;
    if (!ctx.disc) return r;
    for (const auto& xi : x) r.push_back(ctx.disc->plane.inFront(pad<Dim>(xi)) ? 1 : 0);
    return r;
}

void printHeader(std::ostream& log)
{
    log << "    " << std::left;
    char line[160];
    std::snprintf(line, sizeof line, "%-26s %12s %12s %12s %12s %9s %11s\n", "method", "maxErrF",
                  "maxErrG", "l2ErrF", "l2ErrG", "fallbacks", "seconds");
    log << line;
}

void printRow(std::ostream& log, const std::string& method, const ErrorStats& e,
              std::size_t fallbacks, Real seconds)
{
    char line[200];
    std::snprintf(line, sizeof line, "    %-26s %12.4e %12.4e %12.4e %12.4e %9zu %11.3e\n",
                  method.c_str(), e.maxF, e.maxG, e.l2F, e.l2G, fallbacks, seconds);
    log << line;
}

// 1D sets: the exact f and f' sampled finely over the cells, for plotting the exact curve.
void writeExactCurve(const fs::path& file, const Particles<1>& p, const TestFunction& fn)
{
    Real lo = p.x[0][0], hi = lo;
    for (std::size_t i = 0; i < p.size(); ++i) {
        lo = std::min(lo, p.x[i][0] - 0.5 * p.dx[i]);
        hi = std::max(hi, p.x[i][0] + 0.5 * p.dx[i]);
    }
    fs::create_directories(file.parent_path());
    std::ofstream out(file);
    out << "x,f,dfdx\n";
    const int samples = 2000;
    for (int k = 0; k <= samples; ++k) {
        const Vec3 x(lo + (hi - lo) * Real(k) / samples, 0.0, 0.0);
        out << exact(x[0]) << "," << exact(fn.value(x)) << "," << exact(fn.gradient(x)[0]) << "\n";
    }
    if (!out) throw Error("Cannot write " + file.string());
}

template <int Dim>
void runDistribution(Context& ctx, const Spec& spec, const std::vector<Real>& hFactors,
                     std::ostream& log)
{
    const Particles<Dim> p = makeParticles<Dim>(*spec.dict);
    const Kernel& kernel = *ctx.kernels.at(Dim);
    const std::vector<int> region = regions<Dim>(ctx, p.x);
    if constexpr (Dim == 1) {
        for (const NamedFunction& fn : ctx.functions) {
            writeExactCurve(ctx.out / spec.name / "exact" / (fn.name + ".csv"), p, *fn.f);
        }
    }
    for (Real hFactor : hFactors) {
        std::vector<Real> h(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) h[i] = hFactor * p.dx[i];
        const NeighbourList list = gatherNeighbours<Dim>(kernel, p.x, h);

        std::vector<Applied<Dim>> applied;
        for (std::size_t m = 0; m < ctx.sweepMethods; ++m) {
            applied.push_back(applyCorrection<Dim>(*ctx.correction(m, Dim).model, kernel, p.x, p.V,
                                                   h, region, list));
        }
        const std::string hName = "h" + timeName(hFactor);
        for (const NamedFunction& fn : ctx.functions) {
            log << "\n" << spec.name << " (" << Dim << "D, " << p.size() << " particles), hFactor "
                << timeName(hFactor) << ", " << fn.name << "\n";
            printHeader(log);
            const fs::path dir = ctx.out / spec.name / hName / fn.name;
            fs::create_directories(dir);
            for (std::size_t m = 0; m < ctx.sweepMethods; ++m) {
                const Weights<Dim>& w = applied[m].w;
                const Evaluation<Dim> e = evaluate<Dim>(*fn.f, p.x, list, w);
                const std::string& name = ctx.methods[m].name;
                writeCsv<Dim>(dir / (name + ".csv"), p, h, e, w.level);
                writeParticles<Dim>(dir / (name + ".vtp"), p, h, region, e, w.level);
                SummaryRow row{spec.name, fn.name, name,
                               (fs::path(spec.name) / hName / fn.name / (name + ".csv")).string(),
                               hFactor, Dim, p.size(), w.fallbacks, e.err,
                               applied[m].seconds + e.seconds};
                printRow(log, name, row.err, row.fallbacks, row.seconds);
                ctx.summary.push_back(row);
            }
        }
    }
}

void writeSummary(const fs::path& file, const std::vector<SummaryRow>& rows)
{
    std::ofstream out(file);
    out << "distribution,hFactor,function,method,maxErrF,maxErrG,l2ErrF,l2ErrG,fallbacks,seconds,"
           "dimension,particles,file\n";
    for (const auto& r : rows) {
        out << r.distribution << "," << exact(r.hFactor) << "," << r.function << "," << r.method
            << "," << exact(r.err.maxF) << "," << exact(r.err.maxG) << "," << exact(r.err.l2F) << ","
            << exact(r.err.l2G) << "," << r.fallbacks << "," << fmt("%.6e", r.seconds) << "," << r.dim
            << "," << r.particles << "," << r.file << "\n";
    }
    if (!out) throw Error("Cannot write " + file.string());
}

// ---- convergence study ----------------------------------------------------------------------------

struct Convergence {
    const Dictionary* dict = nullptr;
    std::string functionName;
    std::unique_ptr<TestFunction> function;
    Real hFactor = 0.0;
    std::vector<std::size_t> methods; // indices into Context::methods
    std::vector<Real> resolutions;
    std::vector<Spec> distributions;
    std::vector<ConvergenceRow> rows;
};

template <int Dim>
void runConvergence(Context& ctx, Convergence& cv, const Spec& spec, std::ostream& log)
{
    const Kernel& kernel = *ctx.kernels.at(Dim);
    for (Real res : cv.resolutions) {
        const Particles<Dim> p = makeParticles<Dim>(*spec.dict, res);
        const std::vector<int> region = regions<Dim>(ctx, p.x);
        std::vector<Real> h(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) h[i] = cv.hFactor * p.dx[i];
        const NeighbourList list = gatherNeighbours<Dim>(kernel, p.x, h);
        for (std::size_t m : cv.methods) {
            const Applied<Dim> a = applyCorrection<Dim>(*ctx.correction(m, Dim).model, kernel, p.x,
                                                        p.V, h, region, list);
            const Evaluation<Dim> e = evaluate<Dim>(*cv.function, p.x, list, a.w);
            cv.rows.push_back({spec.name, ctx.methods[m].name, res, 1.0 / res, p.size(),
                               a.w.fallbacks, e.err, a.seconds + e.seconds});
        }
        log << "convergence " << spec.name << ", resolution " << timeName(res) << ": " << p.size()
            << " particles\n";
    }
}

// Observed order between two resolutions; empty when an error is zero or not finite.
std::string order(Real e0, Real e1, Real dx0, Real dx1)
{
    const Real q = std::log(e0 / e1) / std::log(dx0 / dx1);
    return std::isfinite(q) && e0 > 0.0 && e1 > 0.0 ? fmt("%.4f", q) : std::string();
}

// Least-squares slope of log(error) against log(dx) (NaN with fewer than two usable points).
Real fittedOrder(const std::vector<Real>& dx, const std::vector<Real>& err)
{
    Real sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t k = 0; k < dx.size(); ++k) {
        if (!(err[k] > 0.0) || !std::isfinite(err[k])) continue;
        const Real X = std::log(dx[k]), Y = std::log(err[k]);
        sx += X, sy += Y, sxx += X * X, sxy += X * Y, ++n;
    }
    if (n < 2) return std::nan("");
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void writeConvergence(const fs::path& file, const Context& ctx, const Convergence& cv,
                      std::ostream& log)
{
    std::ofstream out(file);
    out << "distribution,method,resolution,particles,dx,maxErrF,maxErrG,l2ErrF,l2ErrG,"
           "orderMaxF,orderMaxG,orderL2F,orderL2G,fallbacks,seconds\n";
    log << "\nConvergence of " << cv.functionName << " (hFactor " << timeName(cv.hFactor)
        << "): observed orders, least-squares slopes of log(error) over log(dx)\n";
    char line[200];
    std::snprintf(line, sizeof line, "    %-16s %-26s %10s %10s %10s %10s\n", "distribution",
                  "method", "orderMaxF", "orderMaxG", "orderL2F", "orderL2G");
    log << line;
    for (const Spec& d : cv.distributions) {
        for (std::size_t m : cv.methods) {
            const std::string& method = ctx.methods[m].name;
            std::vector<const ConvergenceRow*> mine; // in resolution order, as they were run
            for (const auto& r : cv.rows) {
                if (r.distribution == d.name && r.method == method) mine.push_back(&r);
            }
            std::vector<Real> dx, eMF, eMG, eLF, eLG;
            for (std::size_t k = 0; k < mine.size(); ++k) {
                const ConvergenceRow& r = *mine[k];
                dx.push_back(r.dx);
                eMF.push_back(r.err.maxF);
                eMG.push_back(r.err.maxG);
                eLF.push_back(r.err.l2F);
                eLG.push_back(r.err.l2G);
                out << r.distribution << "," << r.method << "," << exact(r.resolution) << ","
                    << r.particles << "," << exact(r.dx) << "," << exact(r.err.maxF) << ","
                    << exact(r.err.maxG) << "," << exact(r.err.l2F) << "," << exact(r.err.l2G);
                if (k == 0) {
                    out << ",,,,";
                } else {
                    const ConvergenceRow& q = *mine[k - 1];
                    out << "," << order(q.err.maxF, r.err.maxF, q.dx, r.dx) << ","
                        << order(q.err.maxG, r.err.maxG, q.dx, r.dx) << ","
                        << order(q.err.l2F, r.err.l2F, q.dx, r.dx) << ","
                        << order(q.err.l2G, r.err.l2G, q.dx, r.dx);
                }
                out << "," << r.fallbacks << "," << fmt("%.6e", r.seconds) << "\n";
            }
            std::snprintf(line, sizeof line, "    %-16s %-26s %10.3f %10.3f %10.3f %10.3f\n",
                          d.name.c_str(), method.c_str(), fittedOrder(dx, eMF),
                          fittedOrder(dx, eMG), fittedOrder(dx, eLF), fittedOrder(dx, eLG));
            log << line;
        }
    }
    if (!out) throw Error("Cannot write " + file.string());
}

// ---- reading the case -----------------------------------------------------------------------------

// The sub-dictionaries of `key` in file order, each with its dimension.
std::vector<Spec> readDistributions(const Dictionary& parent, const std::string& key)
{
    const Dictionary& d = parent.subDict(key);
    std::vector<Spec> out;
    for (const auto& name : d.keys()) {
        const Dictionary* s = d.findSubDict(name);
        if (!s) d.error(name, "Each distribution is a dictionary { type ...; dimension ...; ... }");
        out.push_back({name, s, distributionDimension(*s)});
    }
    if (out.empty()) d.error("", "No distributions given");
    return out;
}

// Names in a list of words, with the location of each (for errors about one of them).
std::vector<std::pair<std::string, SourceLocation>> namedList(const Dictionary& d,
                                                              const std::string& key)
{
    const auto names = d.get<std::vector<std::string>>(key);
    const Entry& e = d.entry(key);
    std::vector<std::pair<std::string, SourceLocation>> out;
    for (std::size_t k = 0; k < names.size(); ++k) {
        out.emplace_back(names[k], e.values[0].items[k].location);
    }
    if (out.empty()) d.error(key, "The list '" + key + "' is empty");
    return out;
}

std::size_t addMethod(Context& ctx, const Dictionary* corrections, const std::string& name,
                      const SourceLocation& where, const Dictionary& listedIn, const std::string& key)
{
    for (std::size_t m = 0; m < ctx.methods.size(); ++m) {
        if (ctx.methods[m].name == name) return m;
    }
    Method m{name, nullptr, where};
    if (corrections) {
        m.userDict = corrections->findSubDict(name);
        if (!m.userDict && corrections->findEntry(name)) {
            corrections->error(name, "corrections/" + name + " must be a dictionary { type ...; }");
        }
    }
    if (name.find_first_of("/\\") != std::string::npos || name == "." || name == "..") {
        // The name is also a file name of the output.
        listedIn.error(key, "Method name '" + name
                                + "' must not contain '/' or '\\' or be '.' or '..'");
    }
    ctx.methods.push_back(m);
    return ctx.methods.size() - 1;
}

int run(Case& c, std::ostream& log)
{
    Context ctx;
    const Dictionary& control = c.controlDict();
    control.getOrDefault<std::string>("application", "consistencyTest");
    control.checkUnknownKeys({"application", "libs"});

    const Dictionary& schemes = c.dict("system/sphSchemes");
    ctx.kernelDict = &schemes.subDict("kernel");
    const Dictionary* defaultCorrection = schemes.findSubDict("correction");
    schemes.checkUnknownKeys({});

    const Dictionary& cd = c.dict(dictName);
    ctx.disc = readDiscontinuity(cd);
    const std::vector<Spec> distributions = readDistributions(cd, "distributions");

    // Kernels for every dimension in use (hFactors default to the kernel's hOverDx).
    std::set<int> dims;
    for (const auto& d : distributions) dims.insert(d.dim);
    const Dictionary* convDict = cd.findSubDict("convergence");
    Convergence cv;
    if (convDict) cv.distributions = readDistributions(*convDict, "distributions");
    for (const auto& d : cv.distributions) dims.insert(d.dim);
    for (int dim : dims) ctx.kernels[dim] = Kernel::New(*ctx.kernelDict, dim);
    const Real hOverDx = ctx.kernels.begin()->second->hOverDx();
    const auto hFactors = cd.getOrDefault<std::vector<Real>>("hFactors", {hOverDx});
    if (hFactors.empty()) cd.error("hFactors", "hFactors is empty");
    for (Real f : hFactors) {
        if (!(f > 0.0)) cd.error("hFactors", "hFactors must be positive", "got " + exact(f));
    }

    // Test functions.
    const std::optional<Plane> jump = ctx.disc ? std::optional<Plane>(ctx.disc->plane) : std::nullopt;
    const Dictionary& fns = cd.subDict("functions");
    for (const auto& name : fns.keys()) {
        const Dictionary* f = fns.findSubDict(name);
        if (!f) fns.error(name, "Each function is a dictionary { type ...; ... }");
        ctx.functions.push_back({name, TestFunction::New(*f, jump)});
    }
    if (ctx.functions.empty()) fns.error("", "No functions given");
    fns.checkUnknownKeys({});

    // Methods: the listed names, else the correction of system/sphSchemes.
    const Dictionary* corrections = cd.findSubDict("corrections");
    if (cd.found("methods")) {
        for (const auto& [name, where] : namedList(cd, "methods")) {
            addMethod(ctx, corrections, name, where, cd, "methods");
        }
    } else {
        if (!defaultCorrection) {
            cd.error("", "No methods given",
                     "list them (methods (none fpm ...);) or give correction { type ...; } in "
                     "system/sphSchemes");
        }
        ctx.methods.push_back({defaultCorrection->get<std::string>("type"), defaultCorrection,
                               defaultCorrection->location()});
    }
    ctx.sweepMethods = ctx.methods.size();

    if (convDict) {
        const Dictionary& d = *convDict;
        if (const Dictionary* f = d.findSubDict("function")) {
            cv.functionName = f->get<std::string>("type");
            cv.function = TestFunction::New(*f, jump);
        } else {
            cv.functionName = d.get<std::string>("function");
            const Dictionary* named = fns.findSubDict(cv.functionName);
            if (!named) {
                d.error("function", "Unknown function '" + cv.functionName + "'",
                        "give the name of one of 'functions' or a dictionary { type sin; ... }"
                            + didYouMean(cv.functionName, fns.keys()));
            }
            cv.function = TestFunction::New(*named, jump);
        }
        cv.hFactor = d.getOrDefault<Real>("hFactor", hFactors.front());
        if (!(cv.hFactor > 0.0)) d.error("hFactor", "hFactor must be positive");
        if (d.found("methods")) {
            for (const auto& [name, where] : namedList(d, "methods")) {
                cv.methods.push_back(addMethod(ctx, corrections, name, where, d, "methods"));
            }
        } else {
            for (std::size_t m = 0; m < ctx.sweepMethods; ++m) cv.methods.push_back(m);
        }
        cv.resolutions = d.get<std::vector<Real>>("resolutions");
        if (cv.resolutions.empty()) d.error("resolutions", "No resolutions given");
        for (Real r : cv.resolutions) {
            if (!(r > 0.0)) d.error("resolutions", "Resolutions must be positive");
        }
        d.checkUnknownKeys({});
        cv.dict = convDict;
    }
    if (corrections) corrections->checkUnknownKeys({});
    cd.checkUnknownKeys({});

    // Every correction for every dimension, before anything runs: errors come first.
    for (std::size_t m = 0; m < ctx.methods.size(); ++m) {
        for (int dim : dims) {
            ctx.corrections[{m, dim}] =
                buildCorrection(ctx.methods[m], dim, ctx.disc ? &*ctx.disc : nullptr);
        }
    }
    if (defaultCorrection && cd.findEntry("methods")) {
        // Not used here, but checked like every model the case names.
        buildCorrection({defaultCorrection->get<std::string>("type"), defaultCorrection,
                         defaultCorrection->location()},
                        *dims.begin(), ctx.disc ? &*ctx.disc : nullptr);
    }
    if (ctx.disc) {
        std::vector<std::string> allowed(ctx.disc->readByCorrections.begin(),
                                         ctx.disc->readByCorrections.end());
        allowed.insert(allowed.end(), {"type", "point", "normal"});
        ctx.disc->dict->checkUnknownKeys(allowed);
    }
    // Distributions are checked by building them (cheap next to the weights).
    for (const auto& d : distributions) {
        if (d.dim == 1) makeParticles<1>(*d.dict);
        else if (d.dim == 2) makeParticles<2>(*d.dict);
        else makeParticles<3>(*d.dict);
    }
    for (const auto& d : cv.distributions) {
        const Real r = cv.resolutions.front();
        if (d.dim == 1) makeParticles<1>(*d.dict, r);
        else if (d.dim == 2) makeParticles<2>(*d.dict, r);
        else makeParticles<3>(*d.dict, r);
    }

    log << "kernel " << ctx.kernelDict->get<std::string>("type") << ", hFactors";
    for (Real f : hFactors) log << " " << timeName(f);
    log << ", gather form W(x_i - x_j, h_i), h_i = hFactor dx_i\n";
    if (ctx.disc) {
        log << "discontinuity " << ctx.disc->type << " through (" << ctx.disc->plane.point.transpose()
            << ") normal (" << ctx.disc->plane.normal.transpose() << ")\n";
    }
    log << "methods:\n";
    for (std::size_t m = 0; m < ctx.methods.size(); ++m) {
        const auto& bc = ctx.correction(m, *dims.begin());
        log << "    " << ctx.methods[m].name << ": correction " << bc.model->type()
            << (bc.cut ? ", cut at the discontinuity" : "") << "\n";
    }

    ctx.out = c.path("postProcessing/consistencyTest");
    fs::remove_all(ctx.out);
    fs::create_directories(ctx.out);

    for (const auto& d : distributions) {
        if (d.dim == 1) runDistribution<1>(ctx, d, hFactors, log);
        else if (d.dim == 2) runDistribution<2>(ctx, d, hFactors, log);
        else runDistribution<3>(ctx, d, hFactors, log);
    }
    writeSummary(ctx.out / "summary.csv", ctx.summary);
    log << "\nWrote " << ctx.summary.size() << " setups to " << (ctx.out / "summary.csv").string()
        << "\n";

    if (convDict) {
        for (const auto& d : cv.distributions) {
            if (d.dim == 1) runConvergence<1>(ctx, cv, d, log);
            else if (d.dim == 2) runConvergence<2>(ctx, cv, d, log);
            else runConvergence<3>(ctx, cv, d, log);
        }
        writeConvergence(ctx.out / "convergence.csv", ctx, cv, log);
        log << "Wrote " << (ctx.out / "convergence.csv").string() << "\n";
    }
    log << "\nEnd\n";
    return 0;
}

} // namespace

} // namespace sph::consistency

int main(int argc, char** argv)
{
    sph::Arguments args("consistencyTest",
                        "Consistency of the particle approximations (the seed paper's 1D tests, "
                        "disordered particles, convergence)");
    return sph::runApplication(args, argc, argv, [](sph::Case& c, const sph::Arguments&) {
        return sph::consistency::run(c, std::cout);
    });
}
