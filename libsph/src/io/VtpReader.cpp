// Reads .vtp files written by writeVtp back into a particle set: the restart path. A restart
// from a damaged file must stop with a clear message, never crash or continue from garbage.
// vtkXMLPolyDataReader reports most damage as errors (caught here through observers), but some
// (an unknown array type, a lost header_type, block sizes that make it divide by zero or
// allocate terabytes) crash it. So the XML structure and every appended block header are checked
// first against the file size and the declared sizes, and only a file that passes goes to VTK.
// Supported layouts: appended raw data (zlib, LZ4, LZMA or uncompressed) as libsph and ParaView
// write, and ASCII; inline or base64 binary is refused rather than trusted.
#include "sph/io/ParticleIO.hpp"

#include "sph/core/Error.hpp"
#include "VtkMessages.hpp"

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDataCompressor.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace sph {

namespace {

namespace fs = std::filesystem;

using io::MessageCollector;

// Structure checks of a .vtp before VTK reads it (see the file comment for why).
class LayoutCheck {
public:
    explicit LayoutCheck(const fs::path& file) : file_(file) {}

    void run()
    {
        std::error_code ec;
        fileSize_ = static_cast<std::int64_t>(fs::file_size(file_, ec));
        if (ec) fail("cannot get its size: " + ec.message());
        std::ifstream in(file_, std::ios::binary);
        if (!in) fail("cannot open it");

        // vtkXMLDataParser parses the XML and stops at the raw appended data.
        vtkNew<vtkXMLDataParser> parser;
        vtkNew<MessageCollector> messages;
        parser->AddObserver(vtkCommand::ErrorEvent, messages);
        parser->AddObserver(vtkCommand::WarningEvent, messages);
        parser->SetStream(&in);
        const int ok = parser->Parse();
        parser->SetStream(nullptr);
        if (!ok || !messages->messages.empty()) {
            fail(messages->messages.empty() ? "not valid XML" : messages->joined());
        }
        vtkXMLDataElement* root = parser->GetRootElement();
        if (!root || name(root) != "VTKFile") fail("no <VTKFile> element");
        if (attr(root, "type") != "PolyData") fail("not a PolyData file");

        const std::string order = attr(root, "byte_order");
        if (order != "LittleEndian" && order != "BigEndian") {
            fail("byte_order is '" + order + "', expected LittleEndian or BigEndian");
        }
        swap_ = (order == "BigEndian") != bigEndianHost();
        // Without the attribute VTK assumes 32-bit headers, so the check must too.
        const std::string header = attr(root, "header_type");
        if (header.empty() || header == "UInt32") {
            headerSize_ = 4;
        } else if (header == "UInt64") {
            headerSize_ = 8;
        } else {
            fail("header_type is '" + header + "', expected UInt32 or UInt64");
        }
        const std::string compressor = attr(root, "compressor");
        if (!compressor.empty() && compressor != "vtkZLibDataCompressor"
            && compressor != "vtkLZ4DataCompressor" && compressor != "vtkLZMADataCompressor") {
            fail("unknown compressor '" + compressor + "'");
        }
        compressed_ = !compressor.empty();

        for (int k = 0; k < root->GetNumberOfNestedElements(); ++k) {
            vtkXMLDataElement* e = root->GetNestedElement(k);
            if (name(e) != "AppendedData") continue;
            if (attr(e, "encoding") != "raw") {
                fail("appended data are encoded as '" + attr(e, "encoding")
                     + "'; only raw appended data are supported");
            }
            appended_ = parser->GetAppendedDataPosition();
            if (appended_ <= 0 || appended_ > fileSize_) fail("appended data not found");
        }

        vtkXMLDataElement* poly = root->FindNestedElementWithName("PolyData");
        if (!poly) fail("no <PolyData> element");
        int pieces = 0;
        for (int k = 0; k < poly->GetNumberOfNestedElements(); ++k) {
            vtkXMLDataElement* e = poly->GetNestedElement(k);
            if (name(e) == "Piece") {
                ++pieces;
                piece(e);
            } else if (name(e) == "FieldData") {
                for (vtkXMLDataElement* a : arrays(e)) {
                    array(a, "field data", count(a, "NumberOfTuples", true));
                }
            }
        }
        if (pieces != 1) fail(std::to_string(pieces) + " <Piece> elements, expected 1");
    }

private:
    [[noreturn]] void fail(const std::string& what) const
    {
        throw Error("Cannot read particle file '" + file_.string() + "': " + what);
    }

    static bool bigEndianHost()
    {
        const std::uint16_t one = 1;
        unsigned char first;
        std::memcpy(&first, &one, 1);
        return first == 0;
    }

    static std::string name(vtkXMLDataElement* e) { return e->GetName() ? e->GetName() : ""; }
    static std::string attr(vtkXMLDataElement* e, const char* key)
    {
        const char* v = e->GetAttribute(key);
        return v ? v : "";
    }

    static std::vector<vtkXMLDataElement*> arrays(vtkXMLDataElement* parent)
    {
        std::vector<vtkXMLDataElement*> out;
        for (int k = 0; k < parent->GetNumberOfNestedElements(); ++k) {
            vtkXMLDataElement* e = parent->GetNestedElement(k);
            if (name(e) == "DataArray" || name(e) == "Array") out.push_back(e);
        }
        return out;
    }

    // A non-negative integer attribute, parsed strictly (so VTK reads the same value); -1 when
    // absent and optional.
    std::int64_t count(vtkXMLDataElement* e, const char* key, bool required) const
    {
        const char* v = e->GetAttribute(key);
        if (!v) {
            if (required) fail("<" + name(e) + "> has no " + key);
            return -1;
        }
        std::string s = v;
        const auto first = s.find_first_not_of(" \t\r\n");
        const auto last = s.find_last_not_of(" \t\r\n");
        s = first == std::string::npos ? "" : s.substr(first, last - first + 1);
        std::int64_t n = -1;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
        const bool whole = ec == std::errc() && end == s.data() + s.size();
        if (!whole || n < 0 || n > (std::int64_t(1) << 48)) {
            fail("<" + name(e) + "> " + key + "=\"" + s + "\" is not a valid count");
        }
        return n;
    }

    void piece(vtkXMLDataElement* p)
    {
        const std::int64_t points = count(p, "NumberOfPoints", true);
        std::int64_t cells = 0;
        for (const char* kind : {"Verts", "Lines", "Strips", "Polys"}) {
            const std::string key = std::string("NumberOf") + kind;
            const std::int64_t n = std::max<std::int64_t>(0, count(p, key.c_str(), false));
            cells += n;
            if (vtkXMLDataElement* e = p->FindNestedElementWithName(kind)) {
                for (vtkXMLDataElement* a : arrays(e)) {
                    const std::string role = attr(a, "Name");
                    // offsets: one per cell; connectivity: as many as the offsets say.
                    array(a, kind, role == "offsets" ? n : -1);
                }
            }
        }
        for (int k = 0; k < p->GetNumberOfNestedElements(); ++k) {
            vtkXMLDataElement* e = p->GetNestedElement(k);
            const std::string what = name(e);
            if (what == "PointData" || what == "Points") {
                for (vtkXMLDataElement* a : arrays(e)) {
                    array(a, what, points);
                    if (what == "Points" && components(a) != 3) fail("points are not 3D");
                }
            } else if (what == "CellData") {
                for (vtkXMLDataElement* a : arrays(e)) array(a, what, cells);
            }
        }
    }

    std::int64_t components(vtkXMLDataElement* a) const
    {
        const std::int64_t c = count(a, "NumberOfComponents", false);
        if (c == 0 || c > 4096) fail("array '" + attr(a, "Name") + "' has " + std::to_string(c)
                                     + " components");
        return c < 0 ? 1 : c;
    }

    static int wordSize(const std::string& type)
    {
        if (type == "Int8" || type == "UInt8") return 1;
        if (type == "Int16" || type == "UInt16") return 2;
        if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
        if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
        return 0;
    }

    // One DataArray: a numeric type, a supported format and, when appended, a block header
    // that fits in the file and matches the declared size.
    void array(vtkXMLDataElement* a, const std::string& where, std::int64_t tuples) const
    {
        const std::string label = where + " array '" + attr(a, "Name") + "'";
        const int word = wordSize(attr(a, "type"));
        if (word == 0) fail(label + " has unsupported type '" + attr(a, "type") + "'");
        const std::int64_t comps = components(a);
        const std::int64_t bytes = tuples < 0 ? -1 : tuples * comps * word;
        const std::string format = attr(a, "format");
        if (format == "ascii") {
            // Each value takes at least two characters: no huge allocation for a tiny file.
            if (bytes > 0 && tuples * comps > fileSize_ / 2) fail(label + " is too short");
            return;
        }
        if (format != "appended") {
            fail(label + " has format '" + format + "'; supported: appended (raw), ascii");
        }
        if (appended_ <= 0) fail(label + " is appended but the file has no raw appended data");
        const std::int64_t offset = count(a, "offset", true);
        if (offset > fileSize_ - appended_) fail(label + " starts beyond the end of the file");
        const std::int64_t start = appended_ + offset;
        const std::int64_t left = fileSize_ - start;
        std::int64_t data = 0;
        if (!compressed_) {
            const std::int64_t size = header(start, 0, label);
            data = headerSize_ + size;
            if (bytes >= 0 && size != bytes) {
                fail(label + " holds " + std::to_string(size) + " bytes, expected "
                     + std::to_string(bytes));
            }
        } else {
            // [number of blocks][block size][last block size][compressed size of each block]
            const std::int64_t blocks = header(start, 0, label);
            const std::int64_t blockSize = header(start, 1, label);
            const std::int64_t lastSize = header(start, 2, label);
            if (blocks > (left - 3 * headerSize_) / headerSize_) fail(label + " is truncated");
            if (blocks > 0 && (blockSize <= 0 || lastSize > blockSize)) {
                fail(label + " has invalid block sizes");
            }
            data = (3 + blocks) * headerSize_;
            std::int64_t raw = 0;
            for (std::int64_t b = 0; b < blocks; ++b) {
                const std::int64_t c = header(start, 3 + b, label);
                if (c > left) fail(label + " is truncated");
                data += c;
                raw += (b + 1 < blocks || lastSize == 0) ? blockSize : lastSize;
                // No codec expands data over ~1100 times: anything more is damage, and
                // trusting it would make VTK allocate without limit.
                if (raw > 1100 * (data + 1) + blockSize) fail(label + " has invalid block sizes");
            }
            if (bytes >= 0 && raw != bytes) {
                fail(label + " holds " + std::to_string(raw) + " bytes, expected "
                     + std::to_string(bytes));
            }
        }
        if (data > left) fail(label + " is truncated");
    }

    // Header word `index` of the block at `start` (4 or 8 bytes, in the file's byte order).
    std::int64_t header(std::int64_t start, std::int64_t index, const std::string& label) const
    {
        const std::int64_t at = start + index * headerSize_;
        if (at < 0 || at + headerSize_ > fileSize_) fail(label + " is truncated");
        if (!in_.is_open()) {
            in_.open(file_, std::ios::binary);
            if (!in_.is_open()) fail("cannot open it");
        }
        unsigned char b[8] = {};
        in_.clear();
        in_.seekg(at);
        in_.read(reinterpret_cast<char*>(b), headerSize_);
        if (!in_) fail(label + " is truncated");
        if (swap_) std::reverse(b, b + (headerSize_ == 4 ? 4 : 8)); // (a bound the compiler sees)
        std::uint64_t v = 0;
        if (headerSize_ == 4) {
            std::uint32_t v32;
            std::memcpy(&v32, b, 4);
            v = v32;
        } else {
            std::memcpy(&v, b, 8);
        }
        if (v > (std::uint64_t(1) << 48)) fail(label + " has an invalid block header");
        return static_cast<std::int64_t>(v);
    }

    fs::path file_;
    std::int64_t fileSize_ = 0;
    std::int64_t appended_ = -1;
    std::int64_t headerSize_ = 8;
    bool compressed_ = false;
    bool swap_ = false;
    mutable std::ifstream in_;
};

class Reading {
public:
    explicit Reading(const fs::path& file) : file_(file) {}

    [[noreturn]] void fail(const std::string& what) const
    {
        throw Error("Cannot read particle file '" + file_.string() + "': " + what);
    }

    // Array `name` of the point data with `components` components, or nullptr if absent.
    vtkDataArray* array(vtkPointData* pd, const std::string& name, int components,
                        bool integral, vtkIdType n) const
    {
        vtkAbstractArray* abstract = pd->GetAbstractArray(name.c_str());
        if (!abstract) return nullptr;
        vtkDataArray* a = vtkDataArray::SafeDownCast(abstract);
        if (!a) fail("array '" + name + "' is not numeric");
        check(a, name, components, integral, n);
        return a;
    }

    void check(vtkDataArray* a, const std::string& name, int components, bool integral,
               vtkIdType n) const
    {
        if (a->GetNumberOfComponents() != components) {
            fail("array '" + name + "' has " + std::to_string(a->GetNumberOfComponents())
                 + " components, expected " + std::to_string(components));
        }
        if (a->GetNumberOfTuples() != n) {
            fail("array '" + name + "' has " + std::to_string(a->GetNumberOfTuples())
                 + " values for " + std::to_string(n) + " points");
        }
        if (integral && !isIntegral(a)) {
            fail("array '" + name + "' holds " + a->GetDataTypeAsString()
                 + ", expected an integer type");
        }
        if (!integral && isIntegral(a)) {
            fail("array '" + name + "' holds " + a->GetDataTypeAsString()
                 + ", expected Float64");
        }
    }

    static bool isIntegral(vtkDataArray* a)
    {
        const int t = a->GetDataType();
        return t != VTK_FLOAT && t != VTK_DOUBLE;
    }

    void readScalars(vtkDataArray* a, std::vector<Real>& out) const
    {
        const vtkIdType n = a->GetNumberOfTuples();
        out.resize(static_cast<std::size_t>(n));
        if (auto* d = vtkDoubleArray::SafeDownCast(a)) { // exact bits, no per-value call
            const double* p = d->GetPointer(0);
            std::copy(p, p + n, out.begin());
            return;
        }
        for (vtkIdType i = 0; i < n; ++i) out[i] = a->GetComponent(i, 0);
    }

    // Three components into Vec<Dim>; what lies beyond Dim must be zero, else the file holds a
    // higher-dimensional state that truncation would silently change.
    template <int Dim>
    void readVectors(vtkDataArray* a, const std::string& name, std::vector<Vec<Dim>>& out) const
    {
        const vtkIdType n = a->GetNumberOfTuples();
        out.resize(static_cast<std::size_t>(n));
        auto* doubles = vtkDoubleArray::SafeDownCast(a);
        const double* p = doubles ? doubles->GetPointer(0) : nullptr;
        for (vtkIdType i = 0; i < n; ++i) {
            for (int d = 0; d < 3; ++d) {
                const double v = p ? p[3 * i + d] : a->GetComponent(i, d);
                if (d < Dim) {
                    out[i][d] = v;
                } else if (v != 0.0) {
                    std::ostringstream s;
                    s.precision(17);
                    s << name << " of point " << i << " has component " << d << " = " << v
                      << ", but the set is " << Dim << "D (a file of a " << d + 1
                      << "D case?)";
                    fail(s.str());
                }
            }
        }
    }

    void readIntegers(vtkDataArray* a, const std::string& name, std::vector<int>& out) const
    {
        const vtkIdType n = a->GetNumberOfTuples();
        out.resize(static_cast<std::size_t>(n));
        for (vtkIdType i = 0; i < n; ++i) {
            const double v = a->GetComponent(i, 0); // exact for every value that fits an int
            if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
                fail("array '" + name + "' value " + std::to_string(v) + " of point "
                     + std::to_string(i) + " does not fit an int");
            }
            out[i] = static_cast<int>(v);
        }
    }

    void readIds(vtkDataArray* a, std::vector<Index>& out) const
    {
        const vtkIdType n = a->GetNumberOfTuples();
        out.resize(static_cast<std::size_t>(n));
        if (a->GetDataTypeSize() == 8 && a->GetDataType() != VTK_UNSIGNED_LONG
            && a->GetDataType() != VTK_UNSIGNED_LONG_LONG) {
            // 64-bit signed (Int64 in the file, whichever C++ type VTK chose for it): copy the
            // bits, as a double would round ids beyond 2^53.
            const auto* p = static_cast<const std::int64_t*>(a->GetVoidPointer(0));
            std::copy(p, p + n, out.begin());
            return;
        }
        for (vtkIdType i = 0; i < n; ++i) out[i] = static_cast<Index>(a->GetComponent(i, 0));
    }

private:
    fs::path file_;
};

} // namespace

template <int Dim>
Real readVtp(const fs::path& file, ParticleSet<Dim>& set)
{
    const Reading r(file);
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (!fs::exists(status)) r.fail("no such file");
    if (!fs::is_regular_file(status)) r.fail("not a regular file");
    if (fs::file_size(file, ec) == 0 || ec) r.fail("the file is empty");

    vtkNew<vtkXMLPolyDataReader> reader;
    vtkNew<MessageCollector> messages;
    reader->AddObserver(vtkCommand::ErrorEvent, messages);
    reader->AddObserver(vtkCommand::WarningEvent, messages);
    reader->SetParserErrorObserver(messages);
    reader->SetReaderErrorObserver(messages);
    const std::string name = file.string();
    // CanReadFile parses only the opening of the file: a cheap, clear first check.
    if (!reader->CanReadFile(name.c_str())) r.fail("not a VTK XML PolyData (.vtp) file");
    LayoutCheck(file).run();
    reader->SetFileName(name.c_str());
    // The pipeline executive and the decompressor report failures on objects of their own;
    // observed, they add their words to the message instead of printing to the terminal.
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, messages);
    try {
        reader->UpdateInformation();
        if (vtkXMLDataParser* parser = reader->GetXMLParser()) {
            if (vtkDataCompressor* compressor = parser->GetCompressor()) {
                compressor->AddObserver(vtkCommand::ErrorEvent, messages);
            }
        }
        if (messages->messages.empty()) reader->Update();
    } catch (const std::exception& e) {
        // std::bad_alloc and the like from inside VTK: the file asked for something absurd.
        r.fail(std::string("VTK failed: ") + e.what());
    }
    if (!messages->messages.empty()) r.fail(messages->joined());
    if (reader->GetErrorCode() != 0) {
        r.fail("VTK reader error code " + std::to_string(reader->GetErrorCode()));
    }

    vtkPolyData* poly = reader->GetOutput();
    if (!poly) r.fail("VTK returned no data");
    const vtkIdType n = poly->GetNumberOfPoints();
    vtkPointData* pd = poly->GetPointData();

    vtkDataArray* timeArray = poly->GetFieldData()->GetArray("TimeValue");
    if (!timeArray || timeArray->GetNumberOfTuples() < 1
        || timeArray->GetNumberOfComponents() != 1) {
        r.fail("no field data 'TimeValue' (the time of the file)");
    }
    const Real time = timeArray->GetComponent(0, 0);
    if (!std::isfinite(time)) r.fail("TimeValue is not finite");

    // Fill a copy, so the caller's set is untouched if anything below throws.
    ParticleSet<Dim> out = set;
    out.resize(static_cast<std::size_t>(n));

    if (n > 0) {
        vtkPoints* points = poly->GetPoints();
        if (!points || !points->GetData()) r.fail("no point coordinates");
        vtkDataArray* coords = points->GetData();
        r.check(coords, "Points", 3, false, n);
        r.readVectors<Dim>(coords, "position", out.position);
    }

    // Built-ins first: each must be present, with the right shape. The fields lists of a set put
    // the built-ins first, so those of an empty set say how many there are.
    auto required = [&](const std::string& field, int components, bool integral) {
        vtkDataArray* a = r.array(pd, field, components, integral, n);
        if (!a) r.fail("no point data array '" + field + "'");
        return a;
    };
    ParticleSet<Dim> plain;
    const std::size_t nScalars = plain.scalarFields().size();
    const std::size_t nVectors = plain.vectorFields().size();
    const std::size_t nIntegers = plain.integerFields().size();
    std::set<std::string> builtIn{"id"};
    r.readIds(required("id", 1, true), out.id);
    {
        auto fields = out.vectorFields();
        for (std::size_t k = 0; k < fields.size(); ++k) {
            auto& [field, values] = fields[k];
            if (k < nVectors) {
                r.readVectors<Dim>(required(field, 3, false), field, *values);
                builtIn.insert(field);
            } else {
                std::fill(values->begin(), values->end(), Vec<Dim>::Zero());
            }
        }
    }
    {
        auto fields = out.scalarFields();
        for (std::size_t k = 0; k < fields.size(); ++k) {
            auto& [field, values] = fields[k];
            if (k < nScalars) {
                r.readScalars(required(field, 1, false), *values);
                builtIn.insert(field);
            } else {
                std::fill(values->begin(), values->end(), 0.0); // no stale values of the old set
            }
        }
    }
    {
        auto fields = out.integerFields();
        for (std::size_t k = nIntegers; k < fields.size(); ++k) {
            std::fill(fields[k].second->begin(), fields[k].second->end(), 0);
        }
    }

    // Every other array becomes an extra field of the kind its shape says.
    for (int k = 0; k < pd->GetNumberOfArrays(); ++k) {
        vtkAbstractArray* abstract = pd->GetAbstractArray(k);
        const std::string field = abstract->GetName() ? abstract->GetName() : "";
        if (field.empty()) r.fail("point data array " + std::to_string(k) + " has no name");
        if (builtIn.count(field)) continue;
        vtkDataArray* a = vtkDataArray::SafeDownCast(abstract);
        if (!a) r.fail("array '" + field + "' is not numeric");
        const int components = a->GetNumberOfComponents();
        if (Reading::isIntegral(a)) {
            r.check(a, field, 1, true, n);
            if (out.hasScalar(field) || out.hasVector(field)) {
                r.fail("array '" + field + "' holds integers but the set's field of that name "
                       "does not");
            }
            r.readIntegers(a, field, out.integer(field));
        } else if (components == 1) {
            r.check(a, field, 1, false, n);
            if (out.hasInteger(field) || out.hasVector(field)) {
                r.fail("array '" + field + "' is a scalar but the set's field of that name is not");
            }
            r.readScalars(a, out.scalar(field));
        } else if (components == 3) {
            r.check(a, field, 3, false, n);
            if (out.hasInteger(field) || out.hasScalar(field)) {
                r.fail("array '" + field + "' is a vector but the set's field of that name is not");
            }
            r.readVectors<Dim>(a, field, out.vector(field));
        } else {
            r.fail("array '" + field + "' has " + std::to_string(components)
                   + " components; expected 1 (scalar) or 3 (vector)");
        }
    }

    set = std::move(out);
    return time;
}

template SPH_EXPORT Real readVtp<1>(const fs::path&, ParticleSet<1>&);
template SPH_EXPORT Real readVtp<2>(const fs::path&, ParticleSet<2>&);
template SPH_EXPORT Real readVtp<3>(const fs::path&, ParticleSet<3>&);

} // namespace sph
