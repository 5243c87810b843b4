#pragma once
// The ParaView time series of one particle set, <case>/<set>.pvd: a VTK "Collection" that lists
// each written .vtp with its physical time and its path relative to the case. It is rewritten
// whole after every write (temporary file + rename), so it is valid even if the run dies, and a
// restart loads it, drops the entries after the restart time and continues it.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sph {

class SPH_EXPORT PvdSeries {
public:
    struct Entry {
        Real time;
        std::string file; // relative to the case, '/'-separated: "0.1/fluid.vtp"
    };

    // Manages <casePath>/<setName>.pvd; reads nothing until load().
    PvdSeries(std::filesystem::path casePath, std::string setName);

    const std::filesystem::path& path() const { return path_; }
    const std::vector<Entry>& entries() const { return entries_; } // sorted by time

    // Replaces the entries with those of the existing file; false (and no entries) if there is
    // none. Throws sph::Error naming the file if it exists but is not a valid collection.
    bool load();

    // Adds (or, for a time already listed, replaces) an entry and rewrites the file.
    void add(Real time, const std::string& relativeVtpPath);

    // Drops the entries later than `time` (the restart time) and rewrites the file.
    void truncateAfter(Real time);

    // Rewrites the file from the entries; throws sph::Error naming the file on failure.
    void write() const;

    // Two output times are the same if they differ by rounding only (relative 1e-12).
    static bool sameTime(Real a, Real b);

private:
    void insert(const Entry& e); // keeps entries_ sorted, replaces a time already listed

    std::filesystem::path casePath_;
    std::filesystem::path path_;
    std::vector<Entry> entries_;
};

} // namespace sph
