#pragma once
// The text output of a function object, in OpenFOAM's place for it:
//   <case>/postProcessing/<name>/<startTime>/<name>.dat
// a header "# time col1 col2 ..." then one row per write, flushed about once a second of wall
// time (and by flush()) so that a plot of a running (or killed) case is up to date without a
// write to the disk for every row of every step. On restart (append) the file of the run being continued
// is opened, rows at or after the restart time are dropped (the restarted run writes them again)
// and new rows follow, so the file has no repeated times.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sph {

class SPH_EXPORT DataFile {
public:
    // Significant digits of every number in a row.
    static constexpr int precision = 12;

    // `columns` are the value columns; "time" is always the first column and is added here.
    // Without `append`, <startTime> is timeName(startTime, timePrecision) and any file there is
    // replaced. With `append`, startTime is the restart time and the file continued is that of
    // the latest <startTime> folder not later than it (the run being restarted); if there is
    // none a new file is started. Throws sph::Error naming the file if it cannot be written, if
    // a column name is empty or holds white space, or if the continued file has other columns.
    DataFile(const std::filesystem::path& casePath, const std::string& name, Real startTime,
             const std::vector<std::string>& columns, bool append = false,
             int timePrecision = 6);

    // Writes one row, flushing the file if the last flush is a second (wall time) old or more;
    // values.size() must match the columns.
    void write(Real time, const std::vector<Real>& values);
    // Writes the rows still buffered to the file.
    void flush();

    const std::filesystem::path& path() const { return path_; }
    const std::vector<std::string>& columns() const { return columns_; } // "time" first

private:
    void startNew(const std::string& header);
    void continueFrom(const std::filesystem::path& existing, const std::string& header,
                      Real restartTime);

    std::filesystem::path path_;
    std::vector<std::string> columns_;
    std::ofstream out_;
    std::string row_; // the row being formatted, kept for its capacity
    std::chrono::steady_clock::time_point flushed_ = std::chrono::steady_clock::now();
};

} // namespace sph
