// Particle distributions of consistencyTest (see Distributions.hpp for the keywords).
#include "Distributions.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>

namespace sph::consistency {

namespace {

// A per-axis keyword: one value for all axes or a list of Dim values.
template <int Dim, class T>
std::array<T, Dim> perAxis(const Dictionary& d, const std::string& key, std::optional<T> deflt = {})
{
    std::array<T, Dim> out;
    if (!d.found(key) && deflt) {
        out.fill(*deflt);
        return out;
    }
    const Entry& e = d.entry(key);
    if (e.values.size() == 1 && e.values[0].isList()) {
        const auto v = d.get<std::vector<T>>(key);
        if (v.size() != std::size_t(Dim)) {
            d.error(key, "'" + key + "' needs " + std::to_string(Dim)
                             + " values (one per axis) or a single one for every axis",
                    "got " + std::to_string(v.size()) + " for a " + std::to_string(Dim)
                        + "D distribution");
        }
        for (int a = 0; a < Dim; ++a) out[a] = v[a];
    } else {
        out.fill(d.get<T>(key));
    }
    return out;
}

std::string str(Real x)
{
    std::ostringstream s;
    s << x;
    return s.str();
}

// One particle per cell of a tensor-product grid: cell widths per axis -> positions, volumes.
template <int Dim>
Particles<Dim> tensorGrid(const std::array<std::vector<Real>, Dim>& widths,
                          const std::array<Real, Dim>& origin)
{
    std::array<std::vector<Real>, Dim> centre;
    std::size_t total = 1;
    for (int a = 0; a < Dim; ++a) {
        Real edge = origin[a];
        for (Real w : widths[a]) {
            centre[a].push_back(edge + 0.5 * w);
            edge += w;
        }
        total *= widths[a].size();
    }
    Particles<Dim> p;
    p.x.reserve(total);
    std::array<std::size_t, Dim> k{};
    for (std::size_t n = 0; n < total; ++n) {
        // First axis fastest, so a 1D set is simply ordered by x.
        std::size_t rest = n;
        for (int a = 0; a < Dim; ++a) {
            k[a] = rest % widths[a].size();
            rest /= widths[a].size();
        }
        Vec<Dim> x;
        Real V = 1.0;
        for (int a = 0; a < Dim; ++a) {
            x[a] = centre[a][k[a]];
            V *= widths[a][k[a]];
        }
        p.x.push_back(x);
        p.V.push_back(V);
        p.dx.push_back(std::pow(V, 1.0 / Dim));
    }
    return p;
}

// Lattice of uniform and jittered sets: min, max, and n (or the resolution).
template <int Dim>
Particles<Dim> lattice(const Dictionary& d, std::optional<Real> resolution,
                       std::array<Real, Dim>& width)
{
    const auto lo = perAxis<Dim, Real>(d, "min");
    const auto hi = perAxis<Dim, Real>(d, "max");
    for (int a = 0; a < Dim; ++a) {
        if (!(hi[a] > lo[a])) {
            d.error("max", "max must be larger than min on every axis",
                    "axis " + std::to_string(a) + ": min " + str(lo[a]) + ", max " + str(hi[a]));
        }
    }
    std::array<long long, Dim> n;
    if (resolution) {
        if (d.found("n")) {
            d.error("n", "'n' is set by the convergence study's resolutions",
                    "remove it from this distribution");
        }
        for (int a = 0; a < Dim; ++a) n[a] = std::llround(*resolution * (hi[a] - lo[a]));
    } else {
        n = perAxis<Dim, long long>(d, "n");
    }
    std::array<std::vector<Real>, Dim> widths;
    for (int a = 0; a < Dim; ++a) {
        if (n[a] < 1) d.error(resolution ? "" : "n", "Every axis needs at least one particle");
        width[a] = (hi[a] - lo[a]) / Real(n[a]);
        widths[a].assign(std::size_t(n[a]), width[a]);
    }
    return tensorGrid<Dim>(widths, lo);
}

template <int Dim>
Particles<Dim> geometric(const Dictionary& d, std::optional<Real> resolution)
{
    if (resolution) {
        d.error("type", "A geometric distribution cannot be refined by a resolution",
                "use uniform or jittered distributions in convergence studies");
    }
    const auto origin = perAxis<Dim, Real>(d, "min", Real(0));
    const auto dx0 = perAxis<Dim, Real>(d, "dx0");
    const auto ratio = perAxis<Dim, Real>(d, "ratio");
    const auto n = perAxis<Dim, long long>(d, "n");
    std::array<std::vector<Real>, Dim> widths;
    for (int a = 0; a < Dim; ++a) {
        if (!(dx0[a] > 0.0)) d.error("dx0", "dx0 must be positive");
        if (!(ratio[a] > 0.0)) d.error("ratio", "ratio must be positive");
        if (n[a] < 1) d.error("n", "Every axis needs at least one particle");
        // dx_k = dx0 ratio^k as the paper writes it (not a running product).
        for (long long k = 0; k < n[a]; ++k) widths[a].push_back(dx0[a] * std::pow(ratio[a], Real(k)));
    }
    return tensorGrid<Dim>(widths, origin);
}

template <int Dim>
Particles<Dim> jittered(const Dictionary& d, std::optional<Real> resolution)
{
    std::array<Real, Dim> width;
    Particles<Dim> p = lattice<Dim>(d, resolution, width);
    const Real jitter = d.get<Real>("jitter");
    if (!(jitter >= 0.0 && jitter < 0.5)) {
        d.error("jitter", "jitter must be in [0, 0.5)",
                "it is the largest displacement in units of the spacing; from 0.5 on, particles "
                "could leave their cells and meet");
    }
    const auto seed = d.get<std::uint64_t>("seed");
    std::mt19937_64 random(seed);
    for (auto& x : p.x) {
        for (int a = 0; a < Dim; ++a) {
            // 53 random bits -> [0, 1): independent of the library's uniform_real_distribution.
            const Real u = Real(random() >> 11) * 0x1.0p-53;
            // Per-axis width: a lattice may be anisotropic.
            x[a] += jitter * width[a] * (2.0 * u - 1.0);
        }
    }
    return p;
}

} // namespace

const std::vector<std::string>& distributionTypes()
{
    static const std::vector<std::string> types{"uniform", "geometric", "jittered"};
    return types;
}

int distributionDimension(const Dictionary& dict)
{
    const int dim = dict.get<int>("dimension");
    if (dim < 1 || dim > 3) {
        dict.error("dimension", "dimension must be 1, 2 or 3", "got " + std::to_string(dim));
    }
    return dim;
}

template <int Dim>
Particles<Dim> makeParticles(const Dictionary& dict, std::optional<Real> resolution)
{
    const std::string type = dict.getChoice("type", distributionTypes());
    distributionDimension(dict);
    Particles<Dim> p;
    std::array<Real, Dim> width;
    if (type == "uniform") p = lattice<Dim>(dict, resolution, width);
    else if (type == "geometric") p = geometric<Dim>(dict, resolution);
    else p = jittered<Dim>(dict, resolution);
    dict.checkUnknownKeys({"type", "dimension"});
    return p;
}

template Particles<1> makeParticles<1>(const Dictionary&, std::optional<Real>);
template Particles<2> makeParticles<2>(const Dictionary&, std::optional<Real>);
template Particles<3> makeParticles<3>(const Dictionary&, std::optional<Real>);

} // namespace sph::consistency
