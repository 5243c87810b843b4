// Reading `periodic` and `domain` of system/particleDict (see sph/particles/Periodicity.hpp).
#include "sph/particles/Periodicity.hpp"

#include "sph/core/Dictionary.hpp"

#include <cmath>
#include <sstream>

namespace sph {

namespace {

std::string num(Real x)
{
    std::ostringstream s;
    s.precision(12);
    s << x;
    return s.str();
}

} // namespace

template <int Dim>
Periodicity<Dim> readPeriodicity(const Dictionary& pd, Real dx)
{
    Periodicity<Dim> p;
    if (!pd.found("periodic")) {
        // A domain without periodic axes bounds nothing (yet): refuse it rather than ignore it.
        if (pd.found("domain")) pd.error("domain", "domain is only used with periodic (axes)",
                                         "add e.g. periodic (x); or remove domain");
        return p;
    }
    static const char* names[3] = {"x", "y", "z"};
    std::vector<std::string> valid;
    for (int a = 0; a < Dim; ++a) valid.push_back(names[a]);
    for (const std::string& w : pd.get<std::vector<std::string>>("periodic")) {
        int axis = -1;
        for (int a = 0; a < Dim; ++a) {
            if (w == names[a]) axis = a;
        }
        if (axis < 0) {
            std::string list;
            for (const auto& v : valid) list += " " + v;
            pd.error("periodic", "Unknown periodic axis '" + w + "'",
                     "valid in " + std::to_string(Dim) + "D:" + list + didYouMean(w, valid));
        }
        p.periodic[std::size_t(axis)] = true;
    }
    if (!p.any()) return p; // periodic (): none
    if (!pd.found("domain")) {
        pd.error("periodic", "periodic needs the domain's extent",
                 "add domain { min (...); max (...); } with the periodic box");
    }
    const Dictionary& d = pd.subDict("domain");
    const Vec<Dim> lo = d.get<Vec<Dim>>("min");
    const Vec<Dim> hi = d.get<Vec<Dim>>("max");
    d.checkUnknownKeys({});
    for (int a = 0; a < Dim; ++a) {
        if (!p.periodic[std::size_t(a)]) continue;
        const Real L = hi[a] - lo[a];
        if (!(L > 0)) {
            d.error("max", "The periodic extent along " + std::string(names[a]) + " must be positive",
                    "min " + num(lo[a]) + ", max " + num(hi[a]));
        }
        const Real cells = L / dx;
        if (std::abs(cells - std::round(cells)) > 1e-6 * std::max<Real>(1, cells)) {
            d.error("max", "The periodic extent along " + std::string(names[a]) + " is " + num(cells)
                               + " dx, not a whole number of particle spacings",
                    "choose min, max and dx = " + num(dx) + " so that max - min is a multiple of dx "
                    "(the lattice must continue across the boundary)");
        }
        p.min[a] = lo[a];
        p.length[a] = L;
    }
    return p;
}

template SPH_EXPORT Periodicity<1> readPeriodicity<1>(const Dictionary&, Real);
template SPH_EXPORT Periodicity<2> readPeriodicity<2>(const Dictionary&, Real);
template SPH_EXPORT Periodicity<3> readPeriodicity<3>(const Dictionary&, Real);

} // namespace sph
