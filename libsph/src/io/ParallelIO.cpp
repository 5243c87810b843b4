// Parallel PolyData: pieces and their .pvtp summary (see sph/io/ParallelIO.hpp). The summary is a
// few lines of XML, written here; the pieces are writeVtp's files.
#include "sph/io/ParallelIO.hpp"

#include "sph/core/Error.hpp"
#include "sph/io/ParticleIO.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

namespace sph {

namespace fs = std::filesystem;

namespace {

std::string pieceName(const std::string& name, int rank) { return name + "_" + std::to_string(rank) + ".vtp"; }

// The value of attribute `key` in one XML element's text ("" if absent).
std::string attribute(const std::string& element, const std::string& key)
{
    const std::string k = " " + key + "=\"";
    const auto at = element.find(k);
    if (at == std::string::npos) return "";
    const auto begin = at + k.size();
    return element.substr(begin, element.find('"', begin) - begin);
}

// The <DataArray .../> elements of the section <tag> ... </tag> of a .vtp header.
std::vector<std::string> arraysOf(const std::string& header, const std::string& tag)
{
    std::vector<std::string> out;
    const auto begin = header.find("<" + tag + ">"), end = header.find("</" + tag + ">");
    if (begin == std::string::npos || end == std::string::npos) return out;
    for (auto at = header.find("<DataArray", begin); at != std::string::npos && at < end;
         at = header.find("<DataArray", at + 1)) {
        out.push_back(header.substr(at, header.find('>', at) - at));
    }
    return out;
}

std::string pDataArray(const std::string& element)
{
    std::string s = "<PDataArray type=\"" + attribute(element, "type") + "\" Name=\"" + attribute(element, "Name") + "\"";
    const std::string components = attribute(element, "NumberOfComponents");
    if (!components.empty()) s += " NumberOfComponents=\"" + components + "\"";
    return s + "/>";
}

// The summary for `pieces` pieces, its arrays those of the piece file `sample`.
std::string summary(const fs::path& sample, const std::string& name, int pieces)
{
    std::ifstream in(sample, std::ios::binary);
    std::string header(1 << 16, '\0');
    in.read(header.data(), std::streamsize(header.size()));
    header.resize(std::size_t(in.gcount()));
    header = header.substr(0, header.find("<AppendedData"));
    const auto points = arraysOf(header, "Points");
    if (points.empty()) throw Error(sample.string() + ": no Points array in the header (not written by writeVtp?)");
    std::ostringstream s;
    s << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PPolyData GhostLevel=\"0\">\n    <PPointData>\n";
    for (const std::string& a : arraysOf(header, "PointData")) s << "      " << pDataArray(a) << "\n";
    s << "    </PPointData>\n    <PPoints>\n      " << pDataArray(points.front()) << "\n    </PPoints>\n";
    for (int r = 0; r < pieces; ++r) s << "    <Piece Source=\"" << pieceName(name, r) << "\"/>\n";
    s << "  </PPolyData>\n</VTKFile>\n";
    return s.str();
}

// The extra fields of `from` (not the built-ins, which every set has) created in `to`.
template <int Dim>
void addExtraFields(ParticleSet<Dim>& from, ParticleSet<Dim>& to)
{
    ParticleSet<Dim> plain;
    const std::size_t scalars = plain.scalarFields().size(), vectors = plain.vectorFields().size();
    const auto s = from.scalarFields();
    for (std::size_t k = scalars; k < s.size(); ++k) to.scalar(s[k].first);
    const auto v = from.vectorFields();
    for (std::size_t k = vectors; k < v.size(); ++k) to.vector(v[k].first);
    for (auto& [name, f] : from.integerFields()) to.integer(name);
}

template <int Dim>
void append(ParticleSet<Dim>& set, ParticleSet<Dim>& piece)
{
    const std::size_t at = set.size(), n = piece.size();
    addExtraFields(piece, set);
    set.resize(at + n);
    auto copy = [&](const auto& from, auto& to) { std::copy(from.begin(), from.end(), to.begin() + std::ptrdiff_t(at)); };
    copy(piece.position, set.position);
    copy(piece.id, set.id);
    std::map<std::string, std::vector<Real>*> scalars;
    for (auto& [name, f] : set.scalarFields()) scalars[name] = f;
    for (auto& [name, f] : piece.scalarFields()) copy(*f, *scalars.at(name));
    std::map<std::string, std::vector<Vec<Dim>>*> vectors;
    for (auto& [name, f] : set.vectorFields()) vectors[name] = f;
    for (auto& [name, f] : piece.vectorFields()) copy(*f, *vectors.at(name));
    std::map<std::string, std::vector<int>*> integers;
    for (auto& [name, f] : set.integerFields()) integers[name] = f;
    for (auto& [name, f] : piece.integerFields()) copy(*f, *integers.at(name));
}

} // namespace

template <int Dim>
fs::path writePvtp(const fs::path& folder, const std::string& name, ParticleSet<Dim>& set, Real time,
                   const Communicator& comm)
{
    writeVtp(folder / pieceName(name, comm.rank()), set, time);
    comm.barrier(); // every piece complete
    const fs::path file = folder / (name + ".pvtp");
    if (comm.master()) {
        const fs::path tmp = folder / ("." + name + ".pvtp.tmp");
        {
            std::ofstream out(tmp);
            out << summary(folder / pieceName(name, 0), name, comm.size());
            if (!out) throw Error("Cannot write " + tmp.string());
        }
        std::error_code ec;
        fs::rename(tmp, file, ec);
        if (ec) throw Error("Cannot write " + file.string() + ": " + ec.message());
    }
    comm.barrier(); // the summary too
    return file;
}

std::vector<fs::path> pvtpPieces(const fs::path& pvtp)
{
    std::ifstream in(pvtp);
    if (!in) throw Error("Cannot read " + pvtp.string());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::vector<fs::path> pieces;
    for (auto at = text.find("<Piece"); at != std::string::npos; at = text.find("<Piece", at + 1)) {
        const fs::path source = attribute(text.substr(at, text.find('>', at) - at), "Source");
        if (source.empty()) throw Error(pvtp.string() + ": a Piece without a Source");
        pieces.push_back(source.is_absolute() ? source : pvtp.parent_path() / source);
    }
    if (pieces.empty()) throw Error(pvtp.string() + " lists no pieces (not a parallel PolyData summary?)");
    return pieces;
}

template <int Dim>
Real readPvtp(const fs::path& pvtp, ParticleSet<Dim>& set)
{
    ParticleSet<Dim> all(set.name());
    Real time = 0.0;
    bool first = true;
    for (const fs::path& p : pvtpPieces(pvtp)) {
        if (!fs::exists(p)) throw Error(pvtp.string() + " lists the piece " + p.filename().string() + ", which is missing");
        ParticleSet<Dim> piece(set.name());
        const Real t = readVtp(p, piece);
        if (!first && t != time) {
            std::ostringstream s;
            s.precision(17);
            s << pvtp.string() << ": the piece " << p.filename().string() << " is at time " << t << ", the first at " << time;
            throw Error(s.str());
        }
        time = t;
        first = false;
        append(all, piece);
    }
    addExtraFields(set, all); // extra fields the files lack are kept, as zeros (as readVtp does)
    set = std::move(all);
    return time;
}

#define SPH_PARALLEL_IO(D)                                                                                      \
    template SPH_EXPORT fs::path writePvtp<D>(const fs::path&, const std::string&, ParticleSet<D>&, Real,     \
                                              const Communicator&);                                         \
    template SPH_EXPORT Real readPvtp<D>(const fs::path&, ParticleSet<D>&);
SPH_PARALLEL_IO(1)
SPH_PARALLEL_IO(2)
SPH_PARALLEL_IO(3)
#undef SPH_PARALLEL_IO

fs::path stateFile(const fs::path& dir, const std::string& set)
{
    const fs::path vtp = dir / (set + ".vtp"), pvtp = dir / (set + ".pvtp");
    std::error_code e1, e2;
    const bool hasVtp = fs::exists(vtp, e1), hasPvtp = fs::exists(pvtp, e2);
    if (hasPvtp && (!hasVtp || fs::last_write_time(pvtp, e1) > fs::last_write_time(vtp, e2))) return pvtp;
    return vtp;
}

template <int Dim>
Real readState(const fs::path& file, ParticleSet<Dim>& set)
{
    return file.extension() == ".pvtp" ? readPvtp(file, set) : readVtp(file, set);
}

template SPH_EXPORT Real readState<1>(const fs::path&, ParticleSet<1>&);
template SPH_EXPORT Real readState<2>(const fs::path&, ParticleSet<2>&);
template SPH_EXPORT Real readState<3>(const fs::path&, ParticleSet<3>&);

} // namespace sph
