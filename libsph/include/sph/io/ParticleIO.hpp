#pragma once
// Particle sets as VTK XML PolyData (.vtp): the files ParaView opens and, since they hold the full
// double-precision state, the restart points of a run. Points are padded to 3D; every field of the
// set is point data (vectors padded to 3 components, integers as Int32, "id" as Int64); the time
// is field data "TimeValue", which ParaView shows as the time of the file. Data are appended
// binary, zlib-compressed (lossless, so a restart is bit-for-bit the state that was written).
// VTK stays inside the .cpp files: this header is all a caller needs.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"
#include "sph/particles/ParticleSet.hpp"

#include <filesystem>

namespace sph {

// Writes `set` at `time` to `file`, creating the parent folders. The data go to a hidden temporary
// file in the same folder (".fluid.vtp.tmp") that is then renamed over `file`, so a run killed
// while writing leaves the previous file or the new one, never half of one. Throws sph::Error
// naming the file when it cannot be written or when the set is inconsistent (a field whose size
// differs from the number of particles, two fields of the same name).
template <int Dim>
SPH_EXPORT void writeVtp(const std::filesystem::path& file, ParticleSet<Dim>& set, Real time);

// Reads a file written by writeVtp into `set` (resized to the file's particles) and returns its
// TimeValue. Built-in fields are found by name; other arrays become extra fields: one-component
// floating-point arrays scalars, three-component ones vectors (truncated to Dim), integer ones
// integers. Extra fields of `set` that the file lacks are kept and set to zero. Throws sph::Error
// naming the file and the problem for a missing or unreadable file, a missing built-in array or
// TimeValue, an array of the wrong kind, or coordinates (or vector components) that are non-zero
// beyond Dim; `set` is left unchanged when it throws. The file's structure and block headers are
// checked before VTK reads it, so damaged files give an error, not a crash; accepted layouts are
// appended raw data (compressed or not, as libsph and ParaView write) and ASCII.
template <int Dim>
SPH_EXPORT Real readVtp(const std::filesystem::path& file, ParticleSet<Dim>& set);

extern template SPH_EXPORT void writeVtp<1>(const std::filesystem::path&, ParticleSet<1>&, Real);
extern template SPH_EXPORT void writeVtp<2>(const std::filesystem::path&, ParticleSet<2>&, Real);
extern template SPH_EXPORT void writeVtp<3>(const std::filesystem::path&, ParticleSet<3>&, Real);
extern template SPH_EXPORT Real readVtp<1>(const std::filesystem::path&, ParticleSet<1>&);
extern template SPH_EXPORT Real readVtp<2>(const std::filesystem::path&, ParticleSet<2>&);
extern template SPH_EXPORT Real readVtp<3>(const std::filesystem::path&, ParticleSet<3>&);

} // namespace sph
