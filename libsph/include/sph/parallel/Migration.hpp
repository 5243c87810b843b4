#pragma once
// Moving particles between processes (issue #16): to their subdomains after a decomposition, or
// to their new owners when they have left their box. A particle travels with every field of its
// set (the built-in ones and the named ones), so that none is lost or duplicated and each value
// arrives bit for bit.
#include "sph/core/Export.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/particles/ParticleSet.hpp"

#include <vector>

namespace sph {

// Particle i of `set` goes to process newOwner[i] (this one included). Afterwards the set holds
// the particles this process owns, by source process, then in the source's order (those it kept
// among them, at its own rank). Collective. Fields are matched by name over the processes: a
// process without particles takes on the named fields the others have; a built-in field may be
// empty (unused) if it is on every process. sph::Error, on every process, for an owner outside
// [0, processes), a newOwner not one per particle, or fields that differ between processes that
// have particles.
template <int Dim>
SPH_EXPORT void migrate(ParticleSet<Dim>& set, const std::vector<int>& newOwner,
                        const Communicator& comm = Communicator::world());

extern template SPH_EXPORT void migrate<1>(ParticleSet<1>&, const std::vector<int>&, const Communicator&);
extern template SPH_EXPORT void migrate<2>(ParticleSet<2>&, const std::vector<int>&, const Communicator&);
extern template SPH_EXPORT void migrate<3>(ParticleSet<3>&, const std::vector<int>&, const Communicator&);

} // namespace sph
