#pragma once
// Particle distributions of the consistency tests (one sub-dictionary of `distributions` in
// system/consistencyDict). Every type is a box of cells with one particle per cell; V_i is the
// cell's volume and dx_i = V_i^(1/dim) its spacing, from which h_i = hFactor dx_i (methods.md §3).
//
//   uniform    dimension D; min (D numbers); max (D numbers); n (D integers, or one for all axes);
//              particles at the cell centres: x = min + (k + 1/2) (max - min)/n.
//   geometric  dimension D; min (origin, default 0); dx0 (first cell width); ratio (growth);
//              n (cells); each of dx0, ratio, n one number or D: cell k of an axis is
//              dx0 ratio^k wide, the particle at its centre (the paper's non-uniform set is
//              dx0 0.0628; ratio 1.1; n 10).
//   jittered   the uniform lattice with every coordinate moved by jitter dx u, u uniform in
//              [-1, 1) from a Mersenne twister (std::mt19937_64, fully specified by the standard,
//              so the same seed gives the same particles on every platform); keywords of uniform
//              plus jitter (0 <= jitter < 0.5: particles stay inside their own cell) and seed.
//              V_i stays the lattice cell volume.
//
// For convergence studies `resolution` (cells per unit length) replaces n of uniform and
// jittered; geometric sets have no resolution and are rejected there.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sph::consistency {

template <int Dim>
struct Particles {
    std::vector<Vec<Dim>> x; // positions
    std::vector<Real> V;     // volumes
    std::vector<Real> dx;    // spacings, V^(1/Dim)
    std::size_t size() const { return x.size(); }
};

// The distribution types (what `type` may be).
const std::vector<std::string>& distributionTypes();

// Reads and checks `dimension` (1, 2 or 3).
int distributionDimension(const Dictionary& dict);

// Builds the particles of `dict` (whose dimension is Dim). With `resolution`, n of uniform and
// jittered sets is resolution * (max - min) per axis and must not be given in dict. Checks every
// key of dict (checkUnknownKeys).
template <int Dim>
Particles<Dim> makeParticles(const Dictionary& dict, std::optional<Real> resolution = {});

extern template Particles<1> makeParticles<1>(const Dictionary&, std::optional<Real>);
extern template Particles<2> makeParticles<2>(const Dictionary&, std::optional<Real>);
extern template Particles<3> makeParticles<3>(const Dictionary&, std::optional<Real>);

} // namespace sph::consistency
