#pragma once
// A particle set spread over the processes of a run, written as ParaView's parallel PolyData
// (issue #16): each process writes its piece <folder>/<name>_<rank>.vtp (writeVtp), and the master
// the summary <folder>/<name>.pvtp, which lists the pieces and their arrays; ParaView, and VTK's
// vtkXMLPPolyDataReader, open it as one data set, and a .pvd series can point at it. The summary
// takes its array list from the master's own piece, so the two cannot disagree.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/particles/ParticleSet.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sph {

// Collective over comm; returns the summary's path. Every piece is complete before the summary
// appears (written to a temporary file and renamed, as writeVtp does).
template <int Dim>
SPH_EXPORT std::filesystem::path writePvtp(const std::filesystem::path& folder, const std::string& name,
                                           ParticleSet<Dim>& set, Real time,
                                           const Communicator& comm = Communicator::world());

// The pieces a summary lists, as paths (relative ones resolved against its folder). sph::Error
// naming the file if it cannot be read or lists none.
SPH_EXPORT std::vector<std::filesystem::path> pvtpPieces(const std::filesystem::path& pvtp);

// Every piece into `set`, concatenated in the summary's order (a restart on any number of
// processes then keeps its own subdomain); returns the time. sph::Error naming a missing or
// damaged piece, or pieces whose times differ.
template <int Dim>
SPH_EXPORT Real readPvtp(const std::filesystem::path& pvtp, ParticleSet<Dim>& set);

// A set's file in a time directory: <dir>/<set>.pvtp (a parallel run's pieces) or <dir>/<set>.vtp,
// whichever exists (the newer if both do); the .vtp path if neither does.
SPH_EXPORT std::filesystem::path stateFile(const std::filesystem::path& dir, const std::string& set);
// Reads a .vtp (readVtp) or a .pvtp (readPvtp) by its extension; returns the time.
template <int Dim>
SPH_EXPORT Real readState(const std::filesystem::path& file, ParticleSet<Dim>& set);

} // namespace sph
