// VTK output and restart input: writeVtp/readVtp round trips bit for bit, the files are what
// VTK's own readers expect (compressed appended binary, one vertex per particle, TimeValue), the
// .pvd series survives a restart without repeated times, damaged files give sph::Error instead
// of a crash, function-object data files continue without duplicates, and time names are exact.
#include "sph/case/TimeName.hpp"
#include "sph/core/Error.hpp"
#include "sph/functionObjects/DataFile.hpp"
#include "sph/io/ParticleIO.hpp"
#include "sph/io/PvdSeries.hpp"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkCellType.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using sph::Index;
using sph::ParticleSet;
using sph::Real;

namespace {

// A fresh folder per test under the system temporary directory, removed afterwards.
class TempDir {
public:
    TempDir()
    {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        path_ = fs::temp_directory_path()
              / ("sphIO-" + std::to_string(::getpid()) + "-" + std::to_string(stamp) + "-"
                 + std::to_string(counter++));
        fs::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

std::uint64_t bits(double x)
{
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

std::string slurp(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void spit(const fs::path& file, const std::string& text)
{
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
}

// Random doubles with the awkward ones mixed in: signed zero, denormals, extremes, NaN, inf.
class Values {
public:
    explicit Values(unsigned seed) : rng_(seed) {}
    double real()
    {
        static const double special[] = {-0.0,
                                         std::numeric_limits<double>::denorm_min(),
                                         std::numeric_limits<double>::max(),
                                         -std::numeric_limits<double>::min(),
                                         0.1,
                                         1.0 / 3.0};
        const auto pick = rng_() % 16;
        if (pick < 6) return special[pick];
        return std::uniform_real_distribution<double>(-1e3, 1e3)(rng_);
    }
    int integer() { return static_cast<int>(static_cast<std::uint32_t>(rng_())); }
    Index id() { return static_cast<Index>(rng_()); } // beyond 2^53: a double would round it

private:
    std::mt19937_64 rng_;
};

template <int Dim>
ParticleSet<Dim> randomSet(std::size_t n, unsigned seed)
{
    ParticleSet<Dim> set("fluid");
    set.resize(n);
    Values v(seed);
    for (std::size_t i = 0; i < n; ++i) {
        for (int d = 0; d < Dim; ++d) {
            set.position[i][d] = v.real();
            set.velocity[i][d] = v.real();
        }
        set.mass[i] = v.real();
        set.density[i] = v.real();
        set.pressure[i] = v.real();
        set.volume[i] = v.real();
        set.h[i] = v.real();
        set.id[i] = v.id();
    }
    auto& curvature = set.scalar("curvature");
    auto& normal = set.vector("normal");
    auto& level = set.integer("fallbackLevel");
    for (std::size_t i = 0; i < n; ++i) {
        curvature[i] = v.real();
        for (int d = 0; d < Dim; ++d) normal[i][d] = v.real();
        level[i] = v.integer();
    }
    if (n > 2) {
        curvature[0] = std::numeric_limits<double>::quiet_NaN();
        curvature[1] = -std::numeric_limits<double>::infinity();
        level[0] = std::numeric_limits<int>::min();
        level[1] = std::numeric_limits<int>::max();
    }
    return set;
}

template <int Dim>
void expectSameVectors(const std::vector<sph::Vec<Dim>>& a, const std::vector<sph::Vec<Dim>>& b,
                       const std::string& field)
{
    ASSERT_EQ(a.size(), b.size()) << field;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (int d = 0; d < Dim; ++d) {
            ASSERT_EQ(bits(a[i][d]), bits(b[i][d])) << field << "[" << i << "][" << d << "]";
        }
    }
}

void expectSameScalars(const std::vector<Real>& a, const std::vector<Real>& b,
                       const std::string& field)
{
    ASSERT_EQ(a.size(), b.size()) << field;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(bits(a[i]), bits(b[i])) << field << "[" << i << "]";
    }
}

// Every field of `a` is in `b` with identical bits, and `b` has no other fields. Without
// `names`, extra fields are matched by position only (a damaged name is not detectable).
template <int Dim>
void expectSameSet(ParticleSet<Dim>& a, ParticleSet<Dim>& b, bool names = true)
{
    ASSERT_EQ(a.size(), b.size());
    expectSameVectors<Dim>(a.position, b.position, "position");
    EXPECT_EQ(a.id, b.id);
    const auto as = a.scalarFields(), bs = b.scalarFields();
    ASSERT_EQ(as.size(), bs.size());
    for (std::size_t k = 0; k < as.size(); ++k) {
        if (names) {
            ASSERT_EQ(as[k].first, bs[k].first);
        }
        expectSameScalars(*as[k].second, *bs[k].second, as[k].first);
    }
    const auto av = a.vectorFields(), bv = b.vectorFields();
    ASSERT_EQ(av.size(), bv.size());
    for (std::size_t k = 0; k < av.size(); ++k) {
        if (names) {
            ASSERT_EQ(av[k].first, bv[k].first);
        }
        expectSameVectors<Dim>(*av[k].second, *bv[k].second, av[k].first);
    }
    const auto ai = a.integerFields(), bi = b.integerFields();
    ASSERT_EQ(ai.size(), bi.size());
    for (std::size_t k = 0; k < ai.size(); ++k) {
        if (names) {
            ASSERT_EQ(ai[k].first, bi[k].first);
        }
        EXPECT_EQ(*ai[k].second, *bi[k].second) << ai[k].first;
    }
}

// Counts VTK errors, so a test can demand that VTK itself found nothing wrong.
class ErrorCounter : public vtkCommand {
public:
    static ErrorCounter* New() { return new ErrorCounter; }
    void Execute(vtkObject*, unsigned long, void* data) override
    {
        ++count;
        if (data) last = static_cast<const char*>(data);
    }
    int count = 0;
    std::string last;
};

// Reads with VTK's reader alone (not ours): the file must be valid for ParaView, not just for us.
vtkSmartPointer<vtkPolyData> readWithVtk(const fs::path& file)
{
    vtkNew<vtkXMLPolyDataReader> reader;
    vtkNew<ErrorCounter> errors;
    reader->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->SetParserErrorObserver(errors);
    reader->SetFileName(file.string().c_str());
    reader->Update();
    EXPECT_EQ(errors->count, 0) << file << ": " << errors->last;
    vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
    return out;
}

// The XML part of a .vtp, before the raw appended bytes.
std::string xmlHead(const fs::path& file)
{
    const std::string text = slurp(file);
    return text.substr(0, text.find("<AppendedData"));
}

// Compares VTK's view of a file with the set that was written, array by array, bit for bit.
template <int Dim>
void expectVtkSees(vtkPolyData* poly, ParticleSet<Dim>& set, Real time)
{
    const auto n = static_cast<vtkIdType>(set.size());
    ASSERT_EQ(poly->GetNumberOfPoints(), n);
    vtkDataArray* coords = poly->GetPoints()->GetData();
    EXPECT_EQ(coords->GetDataType(), VTK_DOUBLE);
    ASSERT_EQ(coords->GetNumberOfComponents(), 3);
    for (vtkIdType i = 0; i < n; ++i) {
        for (int d = 0; d < 3; ++d) {
            const double expected = d < Dim ? set.position[i][d] : 0.0;
            ASSERT_EQ(bits(coords->GetComponent(i, d)), bits(expected)) << i << " " << d;
        }
    }
    vtkPointData* pd = poly->GetPointData();
    int arrays = 0;
    for (const auto& [name, f] : set.scalarFields()) {
        auto* a = vtkDoubleArray::SafeDownCast(pd->GetArray(name.c_str()));
        ASSERT_NE(a, nullptr) << name;
        ASSERT_EQ(a->GetNumberOfComponents(), 1) << name;
        for (vtkIdType i = 0; i < n; ++i) ASSERT_EQ(bits(a->GetValue(i)), bits((*f)[i])) << name;
        ++arrays;
    }
    for (const auto& [name, f] : set.vectorFields()) {
        auto* a = vtkDoubleArray::SafeDownCast(pd->GetArray(name.c_str()));
        ASSERT_NE(a, nullptr) << name;
        ASSERT_EQ(a->GetNumberOfComponents(), 3) << name;
        for (vtkIdType i = 0; i < n; ++i) {
            for (int d = 0; d < 3; ++d) {
                const double expected = d < Dim ? (*f)[i][d] : 0.0;
                ASSERT_EQ(bits(a->GetComponent(i, d)), bits(expected)) << name;
            }
        }
        ++arrays;
    }
    for (const auto& [name, f] : set.integerFields()) {
        auto* a = vtkIntArray::SafeDownCast(pd->GetArray(name.c_str()));
        ASSERT_NE(a, nullptr) << name;
        for (vtkIdType i = 0; i < n; ++i) ASSERT_EQ(a->GetValue(i), (*f)[i]) << name;
        ++arrays;
    }
    vtkDataArray* id = pd->GetArray("id");
    ASSERT_NE(id, nullptr);
    EXPECT_EQ(id->GetDataTypeSize(), 8);
    const auto* ids = static_cast<const std::int64_t*>(id->GetVoidPointer(0));
    for (vtkIdType i = 0; i < n; ++i) ASSERT_EQ(ids[i], set.id[i]);
    ++arrays;
    EXPECT_EQ(pd->GetNumberOfArrays(), arrays) << "arrays that are not fields of the set";

    vtkDataArray* t = poly->GetFieldData()->GetArray("TimeValue");
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(t->GetNumberOfTuples(), 1);
    EXPECT_EQ(bits(t->GetComponent(0, 0)), bits(time));
}

template <int Dim>
void roundTrip(std::size_t n, unsigned seed)
{
    TempDir tmp;
    auto written = randomSet<Dim>(n, seed);
    const Real time = 0.1 + 0.2; // 0.30000000000000004: must come back with every bit
    const fs::path file = tmp.path() / "0.3" / "fluid.vtp";
    sph::writeVtp(file, written, time);
    ASSERT_TRUE(fs::is_regular_file(file));

    ParticleSet<Dim> read("fluid");
    EXPECT_EQ(bits(sph::readVtp(file, read)), bits(time));
    expectSameSet(written, read);
    EXPECT_TRUE(read.hasScalar("curvature"));
    EXPECT_TRUE(read.hasVector("normal"));
    EXPECT_TRUE(read.hasInteger("fallbackLevel"));

    auto poly = readWithVtk(file);
    expectVtkSees(poly.Get(), written, time);
}

// A .vtp built with VTK directly, to give our reader what writeVtp would never write.
struct HandMade {
    vtkNew<vtkPolyData> poly;
    explicit HandMade(vtkIdType n, bool withTime = true)
    {
        vtkNew<vtkPoints> points;
        points->SetDataTypeToDouble();
        points->SetNumberOfPoints(n);
        for (vtkIdType i = 0; i < n; ++i) points->SetPoint(i, double(i), 0.0, 0.0);
        poly->SetPoints(points);
        for (const char* name : {"mass", "density", "pressure", "volume", "h"}) add(name, 1);
        add("velocity", 3, 0.0);
        vtkNew<vtkIdTypeArray> id;
        id->SetName("id");
        id->SetNumberOfValues(n);
        for (vtkIdType i = 0; i < n; ++i) id->SetValue(i, i);
        poly->GetPointData()->AddArray(id);
        if (withTime) {
            vtkNew<vtkDoubleArray> t;
            t->SetName("TimeValue");
            t->InsertNextValue(1.5);
            poly->GetFieldData()->AddArray(t);
        }
    }
    void add(const char* name, int components, double value = 1.0)
    {
        vtkNew<vtkDoubleArray> a;
        a->SetName(name);
        a->SetNumberOfComponents(components);
        a->SetNumberOfTuples(poly->GetNumberOfPoints());
        a->Fill(value);
        poly->GetPointData()->AddArray(a);
    }
    void write(const fs::path& file)
    {
        vtkNew<vtkXMLPolyDataWriter> w;
        w->SetInputData(poly);
        w->EncodeAppendedDataOff(); // raw, as ParaView writes; base64 is refused
        w->SetFileName(file.string().c_str());
        ASSERT_EQ(w->Write(), 1);
    }
};

// Runs `f`, which must throw sph::Error whose message contains every one of `words`.
template <class F>
void expectError(F&& f, const std::vector<std::string>& words)
{
    try {
        f();
        ADD_FAILURE() << "no sph::Error thrown";
    } catch (const sph::Error& e) {
        const std::string msg = e.what();
        for (const auto& w : words) EXPECT_NE(msg.find(w), std::string::npos) << msg;
    }
}

} // namespace

// ---- writeVtp / readVtp ------------------------------------------------------------------------

TEST(ParticleIO, RoundTrip1DBitForBit) { roundTrip<1>(57, 1); }
TEST(ParticleIO, RoundTrip2DBitForBit) { roundTrip<2>(1000, 2); }
TEST(ParticleIO, RoundTrip3DBitForBit) { roundTrip<3>(2017, 3); }

TEST(ParticleIO, EmptySetRoundTrips)
{
    TempDir tmp;
    ParticleSet<2> empty("wall");
    empty.scalar("colour");
    const fs::path file = tmp.path() / "0" / "wall.vtp";
    sph::writeVtp(file, empty, 0.0);
    ParticleSet<2> read("wall");
    read.resize(5);
    EXPECT_EQ(sph::readVtp(file, read), 0.0);
    EXPECT_EQ(read.size(), 0u);
    EXPECT_TRUE(read.hasScalar("colour"));
}

TEST(ParticleIO, FileIsCompressedAppendedBinaryDoubles)
{
    TempDir tmp;
    // Constant fields compress to almost nothing: a file much smaller than the raw bytes proves
    // the compressor really runs, not just that the header names it.
    ParticleSet<3> set("fluid");
    set.resize(20000);
    const fs::path file = tmp.path() / "fluid.vtp";
    sph::writeVtp(file, set, 1.0);
    const std::string head = xmlHead(file);
    EXPECT_NE(head.find("type=\"PolyData\""), std::string::npos);
    EXPECT_NE(head.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos) << head;
    EXPECT_NE(head.find("format=\"appended\""), std::string::npos) << head;
    EXPECT_EQ(head.find("format=\"ascii\""), std::string::npos) << head;
    EXPECT_NE(head.find("type=\"Float64\" Name=\"Points\""), std::string::npos) << head;
    EXPECT_NE(head.find("type=\"Int64\" Name=\"id\""), std::string::npos) << head;
    EXPECT_NE(head.find("Name=\"TimeValue\""), std::string::npos) << head;
    EXPECT_NE(slurp(file).find("<AppendedData encoding=\"raw\">"), std::string::npos);
    // Raw bytes per particle: points, velocity, 5 scalars, id, vertex offset and connectivity.
    const std::size_t raw = set.size() * 8 * (3 + 3 + 5 + 1 + 2);
    EXPECT_LT(fs::file_size(file), raw / 10);
}

TEST(ParticleIO, OneVertexCellPerParticle)
{
    TempDir tmp;
    auto set = randomSet<2>(300, 4);
    const fs::path file = tmp.path() / "fluid.vtp";
    sph::writeVtp(file, set, 2.0);
    auto poly = readWithVtk(file);
    ASSERT_EQ(poly->GetNumberOfVerts(), 300);
    EXPECT_EQ(poly->GetNumberOfCells(), 300);
    vtkCellArray* verts = poly->GetVerts();
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < 300; ++c) {
        verts->GetCellAtId(c, ids);
        ASSERT_EQ(ids->GetNumberOfIds(), 1);
        EXPECT_EQ(ids->GetId(0), c);
        EXPECT_EQ(poly->GetCellType(c), VTK_VERTEX);
    }
}

TEST(ParticleIO, ReplacesFileAtomicallyAndLeavesNoTemporary)
{
    TempDir tmp;
    const fs::path file = tmp.path() / "a" / "b" / "fluid.vtp"; // parents are created
    auto first = randomSet<2>(100, 5);
    auto second = randomSet<2>(50, 6);
    sph::writeVtp(file, first, 1.0);
    sph::writeVtp(file, second, 2.0);
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(file.parent_path())) {
        names.push_back(e.path().filename().string());
    }
    EXPECT_EQ(names, std::vector<std::string>{"fluid.vtp"});
    ParticleSet<2> read;
    EXPECT_EQ(sph::readVtp(file, read), 2.0);
    expectSameSet(second, read);
}

TEST(ParticleIO, WriteErrorsNameTheFile)
{
    TempDir tmp;
    spit(tmp.path() / "notAFolder", "x");
    auto set = randomSet<2>(10, 7);
    const fs::path bad = tmp.path() / "notAFolder" / "fluid.vtp";
    expectError([&] { sph::writeVtp(bad, set, 0.0); }, {bad.string()});

    set.scalar("mass"); // an extra field that shadows a built-in would give two "mass" arrays
    expectError([&] { sph::writeVtp(tmp.path() / "x.vtp", set, 0.0); }, {"mass"});

    auto ragged = randomSet<2>(10, 8);
    ragged.density.pop_back();
    expectError([&] { sph::writeVtp(tmp.path() / "y.vtp", ragged, 0.0); }, {"density", "9"});
    EXPECT_FALSE(fs::exists(tmp.path() / "y.vtp"));
}

TEST(ParticleIO, ReadReplacesEveryFieldOfTheSet)
{
    TempDir tmp;
    auto written = randomSet<2>(40, 9);
    const fs::path file = tmp.path() / "fluid.vtp";
    sph::writeVtp(file, written, 3.0);

    // A set with more particles, different values and an extra field the file does not have:
    // nothing of its old state may survive except that field, zeroed.
    auto target = randomSet<2>(100, 10);
    target.scalar("stale");
    std::fill(target.scalar("stale").begin(), target.scalar("stale").end(), 7.0);
    sph::readVtp(file, target);
    ASSERT_EQ(target.size(), 40u);
    for (Real v : target.scalar("stale")) EXPECT_EQ(v, 0.0);
    expectSameVectors<2>(written.position, target.position, "position");
    expectSameScalars(written.mass, target.mass, "mass");
    expectSameScalars(written.scalar("curvature"), target.scalar("curvature"), "curvature");
    EXPECT_EQ(written.id, target.id);
}

TEST(ParticleIO, CoordinatesBeyondDimAreAnError)
{
    TempDir tmp;
    auto set3 = randomSet<3>(20, 11);
    for (auto& p : set3.position) p.z() = 0.0;
    for (auto& v : set3.velocity) v.z() = 0.0;
    for (auto& v : set3.vector("normal")) v.z() = 0.0;
    const fs::path flat = tmp.path() / "flat.vtp";
    sph::writeVtp(flat, set3, 0.0);
    ParticleSet<2> set2;
    EXPECT_NO_THROW(sph::readVtp(flat, set2)); // a 3D file of a flat state is a 2D state
    EXPECT_EQ(set2.size(), 20u);

    set3.position[7].z() = 1e-300;
    const fs::path deep = tmp.path() / "deep.vtp";
    sph::writeVtp(deep, set3, 0.0);
    expectError([&] { sph::readVtp(deep, set2); }, {deep.string(), "position", "point 7"});

    set3.position[7].z() = 0.0;
    set3.velocity[3].z() = -2.0;
    sph::writeVtp(deep, set3, 0.0);
    expectError([&] { sph::readVtp(deep, set2); }, {"velocity", "point 3"});

    ParticleSet<1> set1;
    expectError([&] { sph::readVtp(flat, set1); }, {"position"});
}

TEST(ParticleIO, MissingOrMalformedArraysAreErrors)
{
    TempDir tmp;
    {
        HandMade ok(5);
        ok.write(tmp.path() / "ok.vtp");
        ParticleSet<2> set;
        EXPECT_EQ(sph::readVtp(tmp.path() / "ok.vtp", set), 1.5);
    }
    {
        HandMade m(5);
        m.poly->GetPointData()->RemoveArray("density");
        const fs::path f = tmp.path() / "noDensity.vtp";
        m.write(f);
        ParticleSet<2> set;
        expectError([&] { sph::readVtp(f, set); }, {f.string(), "density"});
    }
    {
        HandMade m(5);
        m.poly->GetPointData()->RemoveArray("id");
        const fs::path f = tmp.path() / "noId.vtp";
        m.write(f);
        ParticleSet<2> set;
        expectError([&] { sph::readVtp(f, set); }, {f.string(), "'id'"});
    }
    {
        HandMade m(5, false);
        const fs::path f = tmp.path() / "noTime.vtp";
        m.write(f);
        ParticleSet<2> set;
        expectError([&] { sph::readVtp(f, set); }, {f.string(), "TimeValue"});
    }
    {
        HandMade m(5);
        m.poly->GetPointData()->RemoveArray("mass");
        m.add("mass", 3); // a vector where a scalar belongs
        const fs::path f = tmp.path() / "vectorMass.vtp";
        m.write(f);
        ParticleSet<2> set;
        expectError([&] { sph::readVtp(f, set); }, {"mass", "components"});
    }
    {
        HandMade m(5);
        m.add("stress", 9); // neither scalar nor vector
        const fs::path f = tmp.path() / "tensor.vtp";
        m.write(f);
        ParticleSet<2> set;
        expectError([&] { sph::readVtp(f, set); }, {"stress", "9"});
    }
    {
        // A failed read leaves the caller's set as it was.
        auto set = randomSet<2>(12, 12);
        const auto before = set.mass;
        HandMade m(5);
        m.poly->GetPointData()->RemoveArray("h");
        const fs::path f = tmp.path() / "noH.vtp";
        m.write(f);
        EXPECT_THROW(sph::readVtp(f, set), sph::Error);
        EXPECT_EQ(set.size(), 12u);
        expectSameScalars(before, set.mass, "mass");
    }
}

TEST(ParticleIO, DamagedFilesThrowAndNeverCrash)
{
    TempDir tmp;
    auto set = randomSet<3>(500, 13);
    const fs::path good = tmp.path() / "good.vtp";
    sph::writeVtp(good, set, 4.0);
    const std::string bytes = slurp(good);
    const std::size_t appended = bytes.find("<AppendedData");
    ASSERT_NE(appended, std::string::npos);
    // The particle data (TimeValue, point data, points) come first in the appended block, then
    // the cell arrays: the first "connectivity" offset is where the particle data end.
    const std::size_t base = bytes.find('_', appended) + 1;
    const std::size_t conn = bytes.find("Name=\"connectivity\"");
    ASSERT_NE(conn, std::string::npos);
    const std::size_t offsetAt = bytes.find("offset=\"", conn) + 8;
    const std::size_t particleDataEnd = base + std::stoul(bytes.substr(offsetAt, 20));
    ASSERT_LT(particleDataEnd, bytes.size());
    ParticleSet<3> read;
    expectError([&] { sph::readVtp(tmp.path() / "missing.vtp", read); },
                {"missing.vtp", "no such file"});
    expectError([&] { sph::readVtp(tmp.path(), read); }, {"not a regular file"});

    const fs::path f = tmp.path() / "damaged.vtp";
    spit(f, "");
    expectError([&] { sph::readVtp(f, read); }, {f.string(), "empty"});

    std::mt19937 rng(14);
    std::string garbage(4096, '\0');
    for (auto& c : garbage) c = static_cast<char>(rng());
    spit(f, garbage);
    expectError([&] { sph::readVtp(f, read); }, {f.string()});

    spit(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"><PolyData><Piece");
    expectError([&] { sph::readVtp(f, read); }, {f.string()});

    // Truncated anywhere: inside the XML, at the start of the data, inside the compressed
    // blocks. A cut into the particle data must be an error; a cut after them (into cell arrays
    // VTK may not need, or the closing tags) may be accepted, but then the state must be exact.
    std::vector<std::size_t> cuts;
    for (std::size_t c = 1; c < appended + 64; c += 37) cuts.push_back(c);
    for (std::size_t c = appended; c < bytes.size(); c += 1 + bytes.size() / 97) cuts.push_back(c);
    for (std::size_t c = particleDataEnd - 16; c < particleDataEnd + 16; ++c) cuts.push_back(c);
    for (std::size_t c = bytes.size() - 200; c < bytes.size(); ++c) cuts.push_back(c);
    int accepted = 0;
    for (const std::size_t cut : cuts) {
        spit(f, bytes.substr(0, cut));
        ParticleSet<3> r;
        bool threw = false;
        try {
            sph::readVtp(f, r);
        } catch (const sph::Error& e) {
            threw = true;
            EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
        }
        if (cut < particleDataEnd) {
            EXPECT_TRUE(threw) << "truncated at " << cut << " of " << bytes.size();
        } else if (!threw) {
            ++accepted;
            expectSameSet(set, r);
        }
    }
    EXPECT_LT(accepted, 200);

    // Bytes overwritten inside the data: zlib's checksum, the block-header checks or the array
    // checks catch it; a read that passes must give the exact state (a hit on an unused byte).
    for (int k = 0; k < 300; ++k) {
        std::string damaged = bytes;
        const std::size_t at = appended + 40 + rng() % (bytes.size() - appended - 48);
        const char fill = k % 3 == 0 ? '\xff' : '\0'; // huge or zero block sizes, or random
        for (int j = 0; j < 8; ++j) damaged[at + j] = k % 3 == 2 ? char(rng()) : fill;
        spit(f, damaged);
        ParticleSet<3> r;
        try {
            sph::readVtp(f, r);
            expectSameSet(set, r);
        } catch (const sph::Error&) {
        }
    }
}

// Damage to the XML part. Each case below crashed vtkXMLPolyDataReader (SIGSEGV, SIGFPE) or made
// it throw std::bad_alloc before readVtp checked the layout itself.
TEST(ParticleIO, DamagedHeadersNeverCrash)
{
    TempDir tmp;
    auto set = randomSet<3>(300, 15);
    const fs::path good = tmp.path() / "good.vtp";
    sph::writeVtp(good, set, 5.0);
    const std::string bytes = slurp(good);
    const std::size_t appended = bytes.find("<AppendedData");
    const fs::path f = tmp.path() / "damaged.vtp";

    auto replaced = [&](const std::string& from, const std::string& to) {
        std::string s = bytes;
        const auto at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? s : s.replace(at, from.size(), to);
    };
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"header_type=", "header_4ype="},            // VTK then reads 32-bit block headers
        {"type=\"Float64\"", "type=\"Float68\""},      // unknown type in the field data
        {"NumberOfPoints=\"300\"", "NumberOfPoints=\"30099999999999\""},
        {"NumberOfPoints=\"300\"", "NumberOfPoints=\"301\""},
        {"NumberOfPoints=\"300\"", "NumberOfPoints=\"-300\""},
        {"NumberOfComponents=\"3\"", "NumberOfComponents=\"0\""},
        {"NumberOfComponents=\"3\"", "NumberOfComponents=\"99999999\""},
        {"offset=\"0\"", "offset=\"99999999999\""},
        {"byte_order=\"LittleEndian\"", "byte_order=\"BigEndian\""},
        {"compressor=\"vtkZLibDataCompressor\"", "compressor=\"vtkNoSuchCompressor\""},
        {"encoding=\"raw\"", "encoding=\"base64\""},
        {"format=\"appended\"", "format=\"binary\""},
        {"<Piece", "<Piece NumberOfPoints=\"1\"/><Piece"},
    };
    for (const auto& [from, to] : cases) {
        spit(f, replaced(from, to));
        ParticleSet<3> r;
        expectError([&] { sph::readVtp(f, r); }, {f.string()});
    }

    // Random single bytes in the XML: an error or, for a byte VTK ignores (a RangeMin digit), the
    // exact state; a changed letter in the name of an extra field cannot be told from a real
    // name, so those are compared by position.
    std::mt19937 rng(16);
    for (int k = 0; k < 500; ++k) {
        std::string damaged = bytes;
        damaged[rng() % appended] = static_cast<char>(rng());
        spit(f, damaged);
        ParticleSet<3> r;
        try {
            sph::readVtp(f, r);
            expectSameSet(set, r, false);
        } catch (const sph::Error&) {
        }
    }
}

// ---- PvdSeries ---------------------------------------------------------------------------------

TEST(PvdSeries, SeriesIsReadableByVtkItself)
{
    TempDir tmp;
    sph::PvdSeries series(tmp.path(), "fluid");
    std::vector<ParticleSet<2>> sets;
    std::vector<Real> times;
    for (int k = 0; k < 3; ++k) {
        const Real t = sph::writeTime(0.0, 0.1, k);
        const std::string rel = sph::timeName(t) + "/fluid.vtp";
        sets.push_back(randomSet<2>(100 + 10 * k, 20 + k));
        times.push_back(t);
        sph::writeVtp(tmp.path() / rel, sets.back(), t);
        series.add(t, rel);
    }
    ASSERT_TRUE(fs::is_regular_file(tmp.path() / "fluid.pvd"));
    EXPECT_EQ(series.path(), tmp.path() / "fluid.pvd");

    vtkNew<vtkXMLDataParser> parser;
    vtkNew<ErrorCounter> errors;
    parser->AddObserver(vtkCommand::ErrorEvent, errors);
    std::ifstream in(tmp.path() / "fluid.pvd");
    parser->SetStream(&in);
    ASSERT_EQ(parser->Parse(), 1);
    EXPECT_EQ(errors->count, 0) << errors->last;
    vtkXMLDataElement* root = parser->GetRootElement();
    ASSERT_NE(root, nullptr);
    EXPECT_STREQ(root->GetName(), "VTKFile");
    EXPECT_STREQ(root->GetAttribute("type"), "Collection");
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    ASSERT_NE(collection, nullptr);
    ASSERT_EQ(collection->GetNumberOfNestedElements(), 3);
    const char* expectedFiles[] = {"0/fluid.vtp", "0.1/fluid.vtp", "0.2/fluid.vtp"};
    for (int k = 0; k < 3; ++k) {
        vtkXMLDataElement* ds = collection->GetNestedElement(k);
        EXPECT_STREQ(ds->GetName(), "DataSet");
        EXPECT_STREQ(ds->GetAttribute("part"), "0");
        ASSERT_STREQ(ds->GetAttribute("file"), expectedFiles[k]);
        EXPECT_EQ(bits(std::stod(ds->GetAttribute("timestep"))), bits(times[k]));
        auto poly = readWithVtk(tmp.path() / ds->GetAttribute("file"));
        expectVtkSees(poly.Get(), sets[k], times[k]);
    }
}

TEST(PvdSeries, RestartTruncatesAndNeverDuplicates)
{
    TempDir tmp;
    {
        sph::PvdSeries run(tmp.path(), "fluid");
        EXPECT_FALSE(run.load()); // no file yet
        for (int k = 0; k <= 5; ++k) {
            const Real t = sph::writeTime(0.0, 0.1, k);
            run.add(t, sph::timeName(t) + "/fluid.vtp");
        }
        ASSERT_EQ(run.entries().size(), 6u);
    }
    sph::PvdSeries restart(tmp.path(), "fluid");
    ASSERT_TRUE(restart.load());
    ASSERT_EQ(restart.entries().size(), 6u);
    const Real t3 = sph::writeTime(0.0, 0.1, 3); // 0.30000000000000004, read back exactly
    EXPECT_EQ(bits(restart.entries()[3].time), bits(t3));

    restart.truncateAfter(t3);
    ASSERT_EQ(restart.entries().size(), 4u); // the restart time itself stays
    EXPECT_NE(slurp(restart.path()).find("timestep=\"0.30000000000000004\""), std::string::npos)
        << "times are written with %.17g";
    restart.add(t3, "0.3/fluid.vtp");         // rewritten by the restarted run: replaced
    restart.add(0.3, "0.3/fluid.vtp");        // the same output time, rounded differently
    for (int k = 4; k <= 6; ++k) {
        const Real t = sph::writeTime(0.0, 0.1, k);
        restart.add(t, sph::timeName(t) + "/fluid.vtp");
    }
    restart.add(0.05, "0.05/fluid.vtp"); // out of order: sorted in

    sph::PvdSeries check(tmp.path(), "fluid");
    ASSERT_TRUE(check.load());
    const auto& e = check.entries();
    ASSERT_EQ(e.size(), 8u);
    for (std::size_t k = 1; k < e.size(); ++k) EXPECT_LT(e[k - 1].time, e[k].time);
    EXPECT_EQ(e[1].file, "0.05/fluid.vtp");
    EXPECT_EQ(e.back().file, "0.6/fluid.vtp");
    // The file on disk, counted directly: one DataSet per time.
    const std::string text = slurp(tmp.path() / "fluid.pvd");
    std::size_t count = 0;
    for (auto p = text.find("<DataSet"); p != std::string::npos; p = text.find("<DataSet", p + 1)) {
        ++count;
    }
    EXPECT_EQ(count, 8u);
    EXPECT_EQ(text.find("0.3/fluid.vtp"), text.rfind("0.3/fluid.vtp"));
    // add(0.3, ...) replaced the entry of 0.30000000000000004, time included.
    EXPECT_NE(text.find("timestep=\"0.29999999999999999\""), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(tmp.path() / ".fluid.pvd.tmp"));
}

TEST(PvdSeries, FileNamesAreEscaped)
{
    TempDir tmp;
    sph::PvdSeries s(tmp.path(), "fluid");
    s.add(1.0, "odd & <name>/\"fluid\".vtp");
    sph::PvdSeries r(tmp.path(), "fluid");
    ASSERT_TRUE(r.load());
    ASSERT_EQ(r.entries().size(), 1u);
    EXPECT_EQ(r.entries()[0].file, "odd & <name>/\"fluid\".vtp");
}

TEST(PvdSeries, DamagedSeriesThrows)
{
    TempDir tmp;
    const fs::path pvd = tmp.path() / "fluid.pvd";
    const std::vector<std::string> bad = {
        "",
        "garbage \x01\x02\x03",
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"0\"",
        "<VTKFile type=\"PolyData\"><Collection/></VTKFile>",
        "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"abc\" file=\"a.vtp\"/>"
        "</Collection></VTKFile>",
        "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"1\"/>"
        "</Collection></VTKFile>",
    };
    for (const auto& text : bad) {
        spit(pvd, text);
        sph::PvdSeries s(tmp.path(), "fluid");
        expectError([&] { s.load(); }, {pvd.string()});
    }
}

// ---- DataFile ----------------------------------------------------------------------------------

namespace {

std::vector<std::string> lines(const fs::path& file)
{
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::vector<double> firstColumn(const fs::path& file)
{
    std::vector<double> out;
    for (const auto& l : lines(file)) {
        if (!l.empty() && l[0] != '#') out.push_back(std::stod(l.substr(0, l.find(' '))));
    }
    return out;
}

} // namespace

TEST(DataFile, HeaderRowsAndOpenFoamPlace)
{
    TempDir tmp;
    const fs::path expected = tmp.path() / "postProcessing" / "probes" / "0.5" / "probes.dat";
    {
        sph::DataFile f(tmp.path(), "probes", 0.5, {"p", "rho"});
        EXPECT_EQ(f.path(), expected);
        EXPECT_EQ(f.columns(), (std::vector<std::string>{"time", "p", "rho"}));
        f.write(0.5, {1.0 / 3.0, -2.5e-7});
        // After flush() (the solvers call it at every output) another process sees the row
        // while the run goes on.
        f.flush();
        const auto now = lines(expected);
        ASSERT_EQ(now.size(), 2u);
        EXPECT_EQ(now[0], "# time p rho");
        EXPECT_EQ(now[1], "0.5 0.333333333333 -2.5e-07");
        // Between flushes, a row written a second or more after the last flush flushes itself.
        std::this_thread::sleep_for(std::chrono::milliseconds(1050));
        f.write(0.6, {1.0, 2.0});
        EXPECT_EQ(lines(expected).size(), 3u);
        expectError([&] { f.write(0.7, {1.0}); }, {"probes.dat", "1 values for 2 columns"});
    }
    EXPECT_EQ(lines(expected).size(), 3u);
    // A new run from the same start time replaces the file.
    sph::DataFile again(tmp.path(), "probes", 0.5, {"p", "rho"});
    EXPECT_EQ(lines(expected).size(), 1u);
    expectError([&] { sph::DataFile(tmp.path(), "probes", 0.5, {"bad name"}); }, {"bad name"});
}

TEST(DataFile, AppendDropsRowsAtAndAfterRestart)
{
    TempDir tmp;
    {
        sph::DataFile run(tmp.path(), "energy", 0.0, {"kinetic"});
        for (int k = 0; k <= 10; ++k) run.write(sph::writeTime(0.0, 0.1, k), {Real(k)});
    }
    const fs::path file = tmp.path() / "postProcessing" / "energy" / "0" / "energy.dat";
    ASSERT_EQ(firstColumn(file).size(), 11u);

    // Restart at the 4th write: 0.30000000000000004, printed in the file as "0.3".
    const Real restart = sph::writeTime(0.0, 0.1, 3);
    {
        sph::DataFile cont(tmp.path(), "energy", restart, {"kinetic"}, true);
        EXPECT_EQ(cont.path(), file); // continues the run's file, no new 0.3 folder
        EXPECT_EQ(firstColumn(file), (std::vector<double>{0.0, 0.1, 0.2}));
        for (int k = 3; k <= 5; ++k) cont.write(sph::writeTime(0.0, 0.1, k), {Real(k)});
    }
    EXPECT_FALSE(fs::exists(tmp.path() / "postProcessing" / "energy" / "0.3"));
    const auto times = firstColumn(file);
    EXPECT_EQ(times, (std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4, 0.5}));
    const auto all = lines(file);
    EXPECT_EQ(all.front(), "# time kinetic");
    EXPECT_EQ(all.size(), 7u);
}

TEST(DataFile, AppendSurvivesAKilledRunAndChecksColumns)
{
    TempDir tmp;
    const fs::path dir = tmp.path() / "postProcessing" / "forces" / "0";
    fs::create_directories(dir);
    // A run killed in the middle of a row.
    spit(dir / "forces.dat", "# time fx fy\n0 1 2\n0.1 3 4\n0.2 5");
    {
        sph::DataFile cont(tmp.path(), "forces", 0.2, {"fx", "fy"}, true);
        cont.write(0.2, {5.0, 6.0});
    }
    EXPECT_EQ(lines(dir / "forces.dat"),
              (std::vector<std::string>{"# time fx fy", "0 1 2", "0.1 3 4", "0.2 5 6"}));

    // Other columns than the run being continued: an error, the file untouched.
    const std::string before = slurp(dir / "forces.dat");
    expectError([&] { sph::DataFile(tmp.path(), "forces", 0.2, {"fx", "fz"}, true); },
                {"forces.dat", "fz"});
    EXPECT_EQ(slurp(dir / "forces.dat"), before);

    // Nothing to continue: a new file under the restart time.
    sph::DataFile fresh(tmp.path(), "other", 0.2, {"a"}, true);
    EXPECT_EQ(fresh.path(), tmp.path() / "postProcessing" / "other" / "0.2" / "other.dat");
    EXPECT_EQ(lines(fresh.path()), std::vector<std::string>{"# time a"});
}

// ---- timeName / writeTime ----------------------------------------------------------------------

TEST(TimeName, GeneralFormatLikeOpenFoam)
{
    EXPECT_EQ(sph::timeName(0.0), "0");
    EXPECT_EQ(sph::timeName(-0.0), "0");
    EXPECT_EQ(sph::timeName(0.1), "0.1");
    EXPECT_EQ(sph::timeName(1e-05), "1e-05");
    EXPECT_EQ(sph::timeName(0.0001), "0.0001");
    EXPECT_EQ(sph::timeName(2.0), "2");
    EXPECT_EQ(sph::timeName(0.02), "0.02");
    EXPECT_EQ(sph::timeName(100.0), "100");
    EXPECT_EQ(sph::timeName(1234567.0), "1.23457e+06");
    EXPECT_EQ(sph::timeName(0.1 + 0.2), "0.3");
    EXPECT_EQ(sph::timeName(0.123456789, 3), "0.123");
    EXPECT_EQ(sph::timeName(0.1 + 0.2, 17), "0.30000000000000004");
    EXPECT_THROW(sph::timeName(std::nan("")), sph::Error);
    EXPECT_THROW(sph::timeName(HUGE_VAL), sph::Error);
    EXPECT_THROW(sph::timeName(1.0, 0), sph::Error);
}

TEST(TimeName, TenthsFromTheWriteIndexAreExact)
{
    for (std::int64_t k = 0; k <= 1000; ++k) {
        // The expected name from integers alone: k/10 with the tenth digit if not zero.
        std::string expected = std::to_string(k / 10);
        if (k % 10 != 0) expected += "." + std::to_string(k % 10);
        const std::string name = sph::timeName(sph::writeTime(0.0, 0.1, k));
        ASSERT_EQ(name, expected) << "k = " << k;
        ASSERT_EQ(name.find("0000"), std::string::npos) << name;
    }
    EXPECT_EQ(sph::timeName(sph::writeTime(0.5, 0.1, 7)), "1.2");
    // The product, not a sum: the thousandth write time is 1000*0.1 exactly, while adding 0.1
    // a thousand times drifts (which is why a running sum must not be used).
    EXPECT_EQ(sph::writeTime(0.0, 0.1, 1000), 1000 * 0.1);
    Real sum = 0;
    for (int k = 0; k < 1000; ++k) sum += 0.1;
    EXPECT_NE(sum, sph::writeTime(0.0, 0.1, 1000));
    EXPECT_EQ(sph::writeTime(2.0, 0.25, 3), 2.75);
}
