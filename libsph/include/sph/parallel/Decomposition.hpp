#pragma once
// Domain decomposition of the particles into subdomains, one per process of a -parallel run
// (issue #16), from system/decomposeParDict as in OpenFOAM:
//   numberOfSubdomains 2;    // must equal the number of processes (mpirun -np 2)
//   method      rcb;         // rcb | sfc
// Without the file: rcb over as many subdomains as processes.
//  - rcb, recursive coordinate bisection: the particles are cut in two across the longest side of
//    their bounding box, the halves in proportion to the subdomains on each side, and so on:
//    subdomains are boxes, whose faces are what the halo exchange has to cross.
//  - sfc, a space-filling (Morton, Z-order) curve through the bounding box, cut into pieces of
//    equal counts: cheaper to redo when the particles move, less compact subdomains.
// Counts are balanced to within one particle per subdomain; ties in a coordinate or curve index
// (a lattice has many) are broken by particle id, so the result depends on the particles alone,
// not on how they are spread over the processes that compute it.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"
#include "sph/parallel/Communicator.hpp"

#include <string>
#include <vector>

namespace sph {

class Case;

struct DecompositionSettings {
    enum class Method { Rcb, Sfc };
    int subdomains = 1;
    Method method = Method::Rcb;
    // haloSkin: how much wider than it must be the halo is built, in units of h, so that it
    // serves until some particle has moved half of that (sph/parallel/DistributedSystem.hpp);
    // 0 rebuilds it before every step.
    Real haloSkin = 1.0;
    // maxImbalance: the max/mean over the processes of their measured work above which the
    // decomposition weights the particles by what their work cost (DistributedSystem::addWork).
    Real maxImbalance = 1.2;
};

// system/decomposeParDict of the case for a run on `processes` processes: sph::Error naming the
// file, line and entry for an unknown method or a numberOfSubdomains other than `processes`.
SPH_EXPORT DecompositionSettings readDecomposition(Case& c, int processes);

// The subdomain, in [0, subdomains), of each of this process's particles (positions, ids: unique
// over all processes). Collective over comm: every process calls it with its own particles, and
// the answer is the one for all particles on one process.
template <int Dim>
SPH_EXPORT std::vector<int> decompose(const std::vector<Vec<Dim>>& positions, const std::vector<Index>& ids,
                                      int subdomains, DecompositionSettings::Method method,
                                      const Communicator& comm = Communicator::world());
// The same with a weight (at least 1) per particle: the subdomains get equal total weights
// (the cost of a particle: a fluid particle's pair loops weigh more than a wall particle's).
template <int Dim>
SPH_EXPORT std::vector<int> decompose(const std::vector<Vec<Dim>>& positions, const std::vector<Index>& ids,
                                      const std::vector<long long>& weights, int subdomains,
                                      DecompositionSettings::Method method,
                                      const Communicator& comm = Communicator::world());

} // namespace sph
