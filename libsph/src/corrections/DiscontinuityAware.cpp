// Discontinuity-aware corrections: the generic wrapper `discontinuityAware` and the ready-made
// dsph (cspm + cut, Liu, Liu & Lam 2003), dfpm (fpm + cut) and kgfDsph (kgf + cut); see
// DiscontinuityAware.hpp. Keywords: type, correction (discontinuityAware only), discontinuity
// { type plane|region; point; normal; }, and the inner model's (e.g. maxConditionNumber).
#include "DiscontinuityAware.hpp"
#include "core/ThreadBlocks.hpp"

#include "sph/core/Error.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace sph {

namespace {

// The inner model, built through the registry from the same dictionary (its keywords sit next
// to the wrapper's). Cuts do not nest: the inner model must not be discontinuity-aware itself.
std::unique_ptr<Correction> makeInner(const Dictionary& dict, const std::string& name,
                                      const std::string& entryKey)
{
    if (name == dict.get<std::string>("type")) {
        dict.error(entryKey,
                   "A discontinuity-aware correction cannot wrap itself ('" + name + "')");
    }
    auto inner = Correction::registry().create(name, dict, entryKey, dict);
    if (dynamic_cast<const DiscontinuityAware*>(inner.get())) {
        dict.error(entryKey, "Correction '" + name + "' is already discontinuity-aware",
                   "name the correction to be cut, e.g. fpm, kgf or cspm");
    }
    return inner;
}

} // namespace

DiscontinuityAware::DiscontinuityAware(const Dictionary& dict)
    : Correction(dict), inner_(makeInner(dict, dict.get<std::string>("correction"), "correction"))
{
    readDiscontinuity(dict);
}

DiscontinuityAware::DiscontinuityAware(const Dictionary& dict, const std::string& inner)
    : Correction(dict), inner_(makeInner(dict, inner, "type"))
{
    readDiscontinuity(dict);
}

void DiscontinuityAware::readDiscontinuity(const Dictionary& dict)
{
    // Read from the caller's sub-dictionary (its queried keys are what callers check), then kept
    // as a copy for the errors only known when the particles' dimension is.
    const Dictionary& d = dict.subDict("discontinuity");
    kind_ = d.getChoice("type", {"plane", "region"}) == "plane" ? Kind::Plane : Kind::Region;
    if (kind_ == Kind::Plane) {
        point_ = d.get<std::vector<Real>>("point");
        normal_ = d.get<std::vector<Real>>("normal");
        Real norm2 = 0.0;
        for (Real n : normal_) norm2 += n * n;
        if (!(norm2 > 0.0)) d.error("normal", "The normal of the discontinuity must not be zero");
    }
    d.checkUnknownKeys({});
    discontinuity_ = d;
}

template <int Dim>
Vec<Dim> DiscontinuityAware::planeVector(const std::vector<Real>& v, const char* key) const
{
    if (v.size() != std::size_t(Dim)) {
        const char* shape = Dim == 1 ? "a point" : Dim == 2 ? "a line" : "a plane";
        discontinuity_.error(key,
                             "The discontinuity '" + std::string(key) + "' has "
                                 + std::to_string(v.size()) + " components but the particles are "
                                 + std::to_string(Dim) + "D",
                             "the discontinuity is " + std::string(shape)
                                 + " given by point and normal, each a vector of "
                                 + std::to_string(Dim) + " numbers");
    }
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = v[std::size_t(d)];
    return x;
}

template <int Dim>
void DiscontinuityAware::cutMask(const PairData<Dim>& p, PairMask& keep) const
{
    const std::size_t n = p.targets();
    std::vector<int> side(n);
    if (kind_ == Kind::Plane) {
        const Vec<Dim> point = planeVector<Dim>(point_, "point");
        const Vec<Dim> normal = planeVector<Dim>(normal_, "normal").normalized();
        for (std::size_t i = 0; i < n; ++i) side[i] = (p.x[i] - point).dot(normal) >= 0.0 ? 1 : 0;
    } else {
        if (p.region.size() != n) {
            discontinuity_.error("type", "A discontinuity of type region needs a region id for"
                                         " every particle, but PairData::region has "
                                             + std::to_string(p.region.size()) + " for "
                                             + std::to_string(n) + " particles");
        }
        side = p.region;
    }
    keep.resize(p.pairs());
    const NeighbourList& list = *p.list;
    const Index nt = Index(n);
#pragma omp parallel for schedule(static) if (nt >= parallelThreshold)
    for (Index i = 0; i < nt; ++i) {
        const int s = side[std::size_t(i)];
        for (Index k = list.offsets[std::size_t(i)]; k < list.offsets[std::size_t(i) + 1]; ++k) {
            keep[std::size_t(k)] = side[std::size_t(list.neighbours[std::size_t(k)])] == s;
        }
    }
}

template <int Dim>
void DiscontinuityAware::run(const PairData<Dim>& p, const PairMask* extra,
                             Weights<Dim>& w) const
{
    checkInput(p, extra);
    PairMask keep;
    cutMask(p, keep);
    if (extra) {
        for (std::size_t k = 0; k < keep.size(); ++k) keep[k] &= (*extra)[k] ? 1 : 0;
    }
    inner_->computeMasked(p, keep, w);
}

void DiscontinuityAware::compute(const PairData<1>& p, Weights<1>& w) const { run(p, nullptr, w); }
void DiscontinuityAware::compute(const PairData<2>& p, Weights<2>& w) const { run(p, nullptr, w); }
void DiscontinuityAware::compute(const PairData<3>& p, Weights<3>& w) const { run(p, nullptr, w); }
void DiscontinuityAware::computeMasked(const PairData<1>& p, const PairMask& keep,
                                       Weights<1>& w) const
{
    run(p, &keep, w);
}
void DiscontinuityAware::computeMasked(const PairData<2>& p, const PairMask& keep,
                                       Weights<2>& w) const
{
    run(p, &keep, w);
}
void DiscontinuityAware::computeMasked(const PairData<3>& p, const PairMask& keep,
                                       Weights<3>& w) const
{
    run(p, &keep, w);
}

// The ready-made combinations of methods.md §2.
struct Dsph : DiscontinuityAware {
    explicit Dsph(const Dictionary& dict) : DiscontinuityAware(dict, "cspm") {}
};
struct Dfpm : DiscontinuityAware {
    explicit Dfpm(const Dictionary& dict) : DiscontinuityAware(dict, "fpm") {}
};
struct KgfDsph : DiscontinuityAware {
    explicit KgfDsph(const Dictionary& dict) : DiscontinuityAware(dict, "kgf") {}
};

} // namespace sph

namespace {
const sph::Register<sph::Correction, sph::DiscontinuityAware> reg{
    "discontinuityAware", "Any correction (entry 'correction') cut at a discontinuity"};
const sph::Register<sph::Correction, sph::Dsph> regDsph{
    "dsph", "Discontinuous SPH: CSPM cut at a discontinuity (Liu, Liu & Lam 2003)"};
const sph::Register<sph::Correction, sph::Dfpm> regDfpm{
    "dfpm", "Discontinuous FPM: FPM cut at a discontinuity, exact for piecewise-linear fields"};
const sph::Register<sph::Correction, sph::KgfDsph> regKgfDsph{
    "kgfDsph", "KGF cut at a discontinuity, exact for piecewise-linear fields"};
} // namespace
