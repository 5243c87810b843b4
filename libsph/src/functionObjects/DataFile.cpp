// Function-object data files (postProcessing/<name>/<startTime>/<name>.dat) and their
// continuation on restart without repeated rows.
#include "sph/functionObjects/DataFile.hpp"

#include "sph/case/TimeName.hpp"
#include "sph/core/Error.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <system_error>

namespace sph {

namespace {

namespace fs = std::filesystem;

std::optional<Real> parseReal(const std::string& s)
{
    Real value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return value;
}

// %.12g in the C locale: the same characters as an ostringstream with precision 12 (checked on
// 2 million values), at a tenth of the cost (a stream and a locale per value were 1-2 us, on the
// serial path of every step, for each value of each function object's row).
void appendFormatted(std::string& out, Real v)
{
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, DataFile::precision);
    out.append(buf, r.ptr);
}

std::string format(Real v)
{
    std::string s;
    appendFormatted(s, v);
    return s;
}

std::vector<std::string> words(const std::string& line)
{
    std::istringstream in(line);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

} // namespace

DataFile::DataFile(const fs::path& casePath, const std::string& name, Real startTime,
                   const std::vector<std::string>& columns, bool append, int timePrecision)
{
    if (name.empty()) throw Error("A function-object data file needs a name");
    const fs::path folder = casePath / "postProcessing" / name;
    const std::string startName = timeName(startTime, timePrecision);
    path_ = folder / startName / (name + ".dat");

    columns_.push_back("time");
    for (const auto& c : columns) {
        if (c.empty() || c.find_first_of(" \t\r\n") != std::string::npos) {
            throw Error("Data file '" + path_.string() + "': column name '" + c
                        + "' is empty or holds white space");
        }
        columns_.push_back(c);
    }
    std::string header = "#";
    for (const auto& c : columns_) header += " " + c;

    if (append) {
        // The run being continued wrote under its own start time: the latest start folder that
        // is not after the restart time (or is named as it is).
        std::optional<fs::path> existing;
        Real best = -HUGE_VAL;
        std::error_code ec;
        for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
            const std::string dir = it->path().filename().string();
            const auto t = parseReal(dir);
            if (!t || !std::isfinite(*t) || !fs::is_regular_file(it->path() / (name + ".dat"))) {
                continue;
            }
            if ((*t <= startTime || dir == startName) && *t > best) {
                best = *t;
                existing = it->path() / (name + ".dat");
            }
        }
        if (existing) {
            path_ = *existing;
            continueFrom(*existing, header, startTime);
            return;
        }
    }
    startNew(header);
}

void DataFile::startNew(const std::string& header)
{
    std::error_code ec;
    fs::create_directories(path_.parent_path(), ec);
    if (ec) {
        throw Error("Cannot create folder '" + path_.parent_path().string() + "': "
                    + ec.message());
    }
    out_.open(path_, std::ios::out | std::ios::trunc);
    if (!out_) throw Error("Cannot open data file '" + path_.string() + "' for writing");
    out_ << header << '\n';
    out_.flush();
    if (!out_) throw Error("Cannot write data file '" + path_.string() + "'");
}

void DataFile::continueFrom(const fs::path& existing, const std::string& header,
                            Real restartTime)
{
    auto fail = [&](const std::string& what) {
        throw Error("Cannot continue data file '" + existing.string() + "': " + what);
    };
    std::ifstream in(existing, std::ios::binary);
    if (!in) fail("cannot open it");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();

    // Rows are compared on the grid they were printed on: a row printed as "0.3" is the
    // restart time 0.30000000000000004 too, and must go.
    const Real restartRow = *parseReal(format(restartTime));
    std::string kept;
    std::size_t pos = 0;
    int lineNo = 0;
    bool headerSeen = false;
    while (pos < text.size()) {
        const std::size_t eol = text.find('\n', pos);
        if (eol == std::string::npos) break; // unterminated last row: a run killed mid-write
        std::string line = text.substr(pos, eol - pos);
        pos = eol + 1;
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto w = words(line);
        if (w.empty()) continue;
        if (w.front()[0] == '#') {
            if (!headerSeen) {
                headerSeen = true;
                if (w != words(header)) {
                    fail("its header '" + line + "' differs from this run's '" + header + "'");
                }
            }
            kept += line + '\n';
            continue;
        }
        if (w.size() != columns_.size()) {
            fail("line " + std::to_string(lineNo) + " has " + std::to_string(w.size())
                 + " columns, expected " + std::to_string(columns_.size()));
        }
        const auto t = parseReal(w.front());
        if (!t) fail("line " + std::to_string(lineNo) + " does not start with a time");
        if (*t < restartRow) kept += line + '\n';
    }
    if (!headerSeen) kept = header + '\n' + kept;

    // Rewrite under a temporary name, so a failure here leaves the old file intact.
    const fs::path tmp = existing.parent_path() / ("." + existing.filename().string() + ".tmp");
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << kept;
        out.close();
        if (!out) fail("cannot write '" + tmp.string() + "'");
    }
    std::error_code ec;
    fs::rename(tmp, existing, ec);
    if (ec) fail("cannot replace it: " + ec.message());

    out_.open(existing, std::ios::out | std::ios::app);
    if (!out_) fail("cannot open it for appending");
}

void DataFile::write(Real time, const std::vector<Real>& values)
{
    if (values.size() + 1 != columns_.size()) {
        throw Error("Data file '" + path_.string() + "': " + std::to_string(values.size())
                    + " values for " + std::to_string(columns_.size() - 1) + " columns");
    }
    row_.clear();
    appendFormatted(row_, time);
    for (const Real v : values) {
        row_ += ' ';
        appendFormatted(row_, v);
    }
    row_ += '\n';
    out_ << row_;
    // A flush per row was a write(2) per function object per step: on the test machine's
    // virtual CPUs a few percent of a two-thread dam-break step, all of it serial.
    const auto now = std::chrono::steady_clock::now();
    if (now - flushed_ >= std::chrono::seconds(1)) {
        out_.flush();
        flushed_ = now;
    }
    if (!out_) throw Error("Cannot write data file '" + path_.string() + "'");
}

void DataFile::flush()
{
    out_.flush();
    flushed_ = std::chrono::steady_clock::now();
    if (!out_) throw Error("Cannot write data file '" + path_.string() + "'");
}

} // namespace sph
