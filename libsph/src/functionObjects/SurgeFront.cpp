// `surgeFront`: dam-break surge front x_f/L against t sqrt(2g/L) (Martin & Moyce 1952).
#include "SurgeFront.hpp"
#include "core/ThreadBlocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace sph {

// A length keyword given in metres, or by default `spacings` particle spacings.
Real SurgeFront::lengthOrSpacings(const std::optional<Real>& value, Real spacings, Real dx,
                      const std::string& name, const char* key)
{
    if (value) return *value;
    if (!(dx > 0.0)) {
        throw Error("Function object '" + name + "': " + key + " defaults to "
                    + std::to_string(spacings) + " dx, but the particle spacing dx is not set"
                    + " (give " + key + " explicitly)");
    }
    return spacings * dx;
}

SurgeFront::SurgeFront(const std::string& name, const Dictionary& dict,
                       const FunctionObjectContext& context)
    : ReducingFunctionObjectOf(name, dict, context),
      L_(dict.get<Real>("L")),
      wallPosition_(dict.getOrDefault<Real>("wallPosition", 0.0)),
      frontOffset_(dict.getOptional<Real>("frontOffset")),
      splashDistance_(dict.getOptional<Real>("splashDistance"))
{
    if (!(L_ > 0.0)) dict.error("L", "L (the initial column width) must be positive");
    if (splashDistance_ && !(*splashDistance_ >= 0.0)) {
        dict.error("splashDistance", "splashDistance must be >= 0 (0 switches it off)");
    }
    dict.checkUnknownKeys({"type"}); // before the file is created: a typo leaves no empty file
    openFile({"xFront", "T", "Z"});
}

namespace {

// A candidate: its coordinate, ties broken by index, so that the candidates have one order
// (outermost first) whatever the thread count.
struct Candidate {
    Real x;
    std::int32_t i;
};
bool outer(const Candidate& a, const Candidate& b) { return a.x > b.x || (a.x == b.x && a.i > b.i); }

// The `count` outermost candidates (outermost first) that come after `after` (if given), by a
// parallel scan: each thread keeps its own `count` outermost, and the lists are merged.
template <int Dim>
std::vector<Candidate> outermostAfter(const std::vector<Vec<Dim>>& x, std::size_t candidates, int axis,
                                      Real below, const Candidate* after, std::size_t count)
{
    const Index n = Index(candidates);
    std::vector<Candidate> out;
#pragma omp parallel if (n >= parallelThreshold)
    {
        std::vector<Candidate> mine;
#pragma omp for schedule(static) nowait
        for (Index k = 0; k < n; ++k) {
            const std::size_t i = std::size_t(k);
            if (!(x[i][0] < below)) continue;
            const Candidate c{x[i][axis], std::int32_t(i)};
            if (!std::isfinite(c.x) || (after && !outer(*after, c))) continue;
            if (mine.size() == count && !outer(c, mine.back())) continue;
            mine.insert(std::upper_bound(mine.begin(), mine.end(), c, outer), c);
            if (mine.size() > count) mine.pop_back();
        }
#pragma omp critical(sphSurgeFrontMerge)
        out.insert(out.end(), mine.begin(), mine.end());
    }
    std::sort(out.begin(), out.end(), outer);
    if (out.size() > count) out.resize(count);
    return out;
}

// attached[b] != 0 if another point of x lies closer than sqrt(d2) to candidate b.
template <int Dim>
std::vector<char> attached(const std::vector<Vec<Dim>>& x, const std::vector<Candidate>& batch, Real d2)
{
    const Index n = Index(x.size());
    std::vector<char> out(batch.size(), 0);
#pragma omp parallel if (n >= parallelThreshold)
    {
        std::vector<char> mine(batch.size(), 0);
#pragma omp for schedule(static) nowait
        for (Index k = 0; k < n; ++k) {
            for (std::size_t b = 0; b < batch.size(); ++b) {
                const std::int32_t i = batch[b].i;
                mine[b] |= k != i && (x[std::size_t(k)] - x[std::size_t(i)]).squaredNorm() < d2;
            }
        }
#pragma omp critical(sphSurgeFrontMerge)
        for (std::size_t b = 0; b < batch.size(); ++b) out[b] |= mine[b];
    }
    return out;
}

} // namespace

template <int Dim>
Real SurgeFront::outermost(const std::vector<Vec<Dim>>& x, std::size_t candidates, int axis, Real below,
                           Real splashDistance)
{
    // Candidates from the outermost inwards; an isolated one (no other particle within
    // splashDistance) is a splash. They are found and tested in batches of 1, 2, 4, ... by
    // parallel scans of x: the first candidate usually counts, so a step costs two scans (this
    // runs every step; a heap or a neighbour grid of all particles would be serial work).
    const Real d2 = splashDistance * splashDistance;
    std::vector<Candidate> batch;
    for (std::size_t count = 1;; count *= 2) {
        const Candidate* after = batch.empty() ? nullptr : &batch.back();
        std::vector<Candidate> next = outermostAfter<Dim>(x, candidates, axis, below, after, count);
        if (next.empty()) break;
        if (!(splashDistance > 0.0)) return next.front().x;
        const std::vector<char> near = attached<Dim>(x, next, d2);
        for (std::size_t b = 0; b < next.size(); ++b) {
            if (near[b]) return next[b].x;
        }
        if (next.size() < count) break;
        batch.swap(next);
    }
    return -std::numeric_limits<Real>::infinity();
}

template <int Dim>
FunctionObject::Parts SurgeFront::partsOf(const FluidSystem<Dim>& s, std::size_t owned) const
{
    const Real anywhere = std::numeric_limits<Real>::infinity(); // no band: every particle
    return {{}, {outermost<Dim>(s.fluid.position, owned, 0, anywhere, reach(s.dx))}};
}

template <int Dim>
void SurgeFront::totalsRow(const FluidSystem<Dim>& s, const Parts& total)
{
    const Real offset = lengthOrSpacings(frontOffset_, 0.5, s.dx, name(), "frontOffset");
    const Real outer = total.maxima.at(0);
    const Real xFront = std::isfinite(outer) ? outer - wallPosition_ + offset : std::numeric_limits<Real>::quiet_NaN();
    const Real g = s.gravity.norm();
    file_->write(s.time, {xFront, s.time * std::sqrt(2.0 * g / L_), xFront / L_});
}

#define SPH_SURGE_FRONT_INSTANTIATE(D)                                                          \
    template Real SurgeFront::outermost<D>(const std::vector<Vec<D>>&, std::size_t, int, Real, Real);      \
    template FunctionObject::Parts SurgeFront::partsOf<D>(const FluidSystem<D>&, std::size_t) const; \
    template void SurgeFront::totalsRow<D>(const FluidSystem<D>&, const Parts&);
SPH_SURGE_FRONT_INSTANTIATE(1)
SPH_SURGE_FRONT_INSTANTIATE(2)
SPH_SURGE_FRONT_INSTANTIATE(3)
#undef SPH_SURGE_FRONT_INSTANTIATE

} // namespace sph

namespace {
const sph::Register<sph::FunctionObject, sph::SurgeFront> reg{
    "surgeFront", "Dam-break surge front x/L vs t sqrt(2g/L) (Martin & Moyce 1952)"};
} // namespace
