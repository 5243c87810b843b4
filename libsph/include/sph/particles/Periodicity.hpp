#pragma once
// Periodic boundaries: the axes along which the domain repeats, and its extent along them.
// A pair interacts through its minimum image (the nearest of the periodic copies), and positions
// are wrapped into [min, max) along the periodic axes. Read from system/particleDict:
//
//   periodic    (x y);                        axes that repeat (x, y, z; default none)
//   domain      { min (0 0); max (1 1); }     required with periodic; only the periodic axes'
//                                             components are used
//
// Each periodic extent max - min must be a whole number of dx (the lattice continues across the
// boundary) and, for the search, at least twice the kernel radius (each pair has one image).
// Wall boxes must be open on periodic axes (walls across a period would be a second boundary).
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <array>
#include <cmath>
#include <string>

namespace sph {

class Dictionary;

template <int Dim>
struct Periodicity {
    std::array<bool, Dim> periodic{};  // per axis
    Vec<Dim> min = Vec<Dim>::Zero();   // the domain along the periodic axes
    Vec<Dim> length = Vec<Dim>::Zero();

    bool any() const
    {
        for (bool p : periodic) {
            if (p) return true;
        }
        return false;
    }

    // The minimum image of a displacement d = x_j - x_i. Exact (one subtraction) for |d| < 1.5
    // periods, which holds for positions within half a period of the box; wrap() keeps them in it.
    Vec<Dim> minimumImage(Vec<Dim> d) const
    {
        for (int a = 0; a < Dim; ++a) {
            if (!periodic[std::size_t(a)]) continue;
            const Real L = length[a];
            if (d[a] > 0.5 * L) d[a] -= L;
            else if (d[a] < -0.5 * L) d[a] += L;
        }
        return d;
    }

    // x moved by whole periods into [min, min + length) along the periodic axes.
    Vec<Dim> wrap(Vec<Dim> x) const
    {
        for (int a = 0; a < Dim; ++a) {
            if (!periodic[std::size_t(a)]) continue;
            const Real L = length[a];
            const Real lo = min[a];
            if (x[a] >= lo && x[a] < lo + L) continue; // the usual case: no rounding at all
            x[a] -= L * std::floor((x[a] - lo) / L);
            if (!(x[a] < lo + L)) x[a] = lo; // rounding landed on the far face
            if (x[a] < lo) x[a] = lo;
        }
        return x;
    }
};

// The periodicity of system/particleDict (`periodic`, `domain`; none if `periodic` is absent).
// dx checks that every periodic extent is a whole number of particle spacings. Throws sph::Error
// naming the file, line and entry.
template <int Dim>
SPH_EXPORT Periodicity<Dim> readPeriodicity(const Dictionary& particleDict, Real dx);

extern template SPH_EXPORT Periodicity<1> readPeriodicity<1>(const Dictionary&, Real);
extern template SPH_EXPORT Periodicity<2> readPeriodicity<2>(const Dictionary&, Real);
extern template SPH_EXPORT Periodicity<3> readPeriodicity<3>(const Dictionary&, Real);

} // namespace sph
