// The annotated case dictionaries of etc/caseDicts: every file parses, names itself in its
// FoamFile header, and holds valid values (registered model names, numbers where numbers are
// read). The flow files together are the 2D dam break: a case built from them passes every check
// damBreakFoam makes before its first step (time control, particles, solver, function objects,
// and no keyword the code does not read), so the annotated copies cannot silently rot.
#include "sph/case/Case.hpp"
#include "sph/case/TimeControl.hpp"
#include "sph/core/Dictionary.hpp"
#include "sph/core/Error.hpp"
#include "sph/corrections/Correction.hpp"
#include "sph/functionObjects/FunctionObject.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/EquationOfState.hpp"
#include "sph/physics/FlowRun.hpp"
#include "sph/physics/FluidSystem.hpp"
#include "sph/physics/WcsphSolver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using sph::Dictionary;
using sph::Real;

const fs::path caseDicts = fs::path(SPH_SOURCE_DIR) / "etc" / "caseDicts";

// Where each annotated file goes in a case.
const std::map<std::string, std::string> caseLocation{
    {"controlDict", "system/controlDict"},
    {"sphSchemes", "system/sphSchemes"},
    {"sphSolution", "system/sphSolution"},
    {"particleDict", "system/particleDict"},
    {"consistencyDict", "system/consistencyDict"},
    {"stabilityDict", "system/stabilityDict"},
    {"physicalProperties", "constant/physicalProperties"},
    {"g", "constant/g"},
};

Dictionary readDict(const std::string& name)
{
    return Dictionary::read(caseDicts / name, "etc/caseDicts/" + name);
}

std::string readText(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool isNumber(const Dictionary& d, const std::string& key)
{
    const sph::Entry* e = d.findEntry(key);
    return e && !e->isDict() && e->values.size() == 1
           && e->values[0].kind == sph::Value::Kind::Number;
}

// A list of `n` numbers.
bool isNumberList(const Dictionary& d, const std::string& key, std::size_t n)
{
    const sph::Entry* e = d.findEntry(key);
    if (!e || e->isDict() || e->values.size() != 1 || !e->values[0].isList()) return false;
    const auto& items = e->values[0].items;
    return items.size() == n && std::all_of(items.begin(), items.end(), [](const sph::Value& v) {
               return v.kind == sph::Value::Kind::Number;
           });
}

class TempCase {
public:
    TempCase()
    {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        root_ = fs::temp_directory_path()
              / ("sphCaseDicts-" + std::to_string(::getpid()) + "-" + std::to_string(stamp) + "-"
                 + std::to_string(counter++));
        fs::create_directories(root_ / "system");
        fs::create_directories(root_ / "constant");
    }
    ~TempCase()
    {
        std::error_code ec;
        fs::remove_all(root_, ec);
    }
    void copy(const std::string& name) const
    {
        fs::copy_file(caseDicts / name, root_ / caseLocation.at(name),
                      fs::copy_options::overwrite_existing);
    }
    const fs::path& root() const { return root_; }

private:
    fs::path root_;
};

} // namespace

// ---- every file -------------------------------------------------------------------------------

TEST(CaseDicts, EveryDictionaryIsThereAndParses)
{
    std::set<std::string> present;
    for (const auto& entry : fs::directory_iterator(caseDicts)) {
        if (!entry.is_regular_file()) continue;
        const std::string name = entry.path().filename().string();
        if (name[0] == '.' || name.back() == '~') continue;
        present.insert(name);
        SCOPED_TRACE(name);
        EXPECT_NO_THROW(readDict(name));
        // OpenFOAM style: a FoamFile header naming the file, and an entry in caseLocation.
        const std::string text = readText(entry.path());
        EXPECT_NE(text.find("FoamFile"), std::string::npos);
        EXPECT_NE(text.find("object " + name + ";"), std::string::npos)
            << "the FoamFile header should say `object " << name << ";`";
        EXPECT_NE(text.find("//"), std::string::npos) << "no annotations";
        EXPECT_TRUE(caseLocation.count(name)) << "unexpected file etc/caseDicts/" << name;
    }
    for (const auto& [name, where] : caseLocation) {
        EXPECT_TRUE(present.count(name)) << "etc/caseDicts/" << name << " (" << where << ") is missing";
    }
}

// ---- system/controlDict -------------------------------------------------------------------------

TEST(CaseDicts, ControlDict)
{
    const Dictionary d = readDict("controlDict");
    EXPECT_EQ(d.get<std::string>("application"), "damBreakFoam");
    EXPECT_TRUE(d.get<std::vector<std::string>>("libs").empty());
    EXPECT_NO_THROW(d.getChoice("startFrom", {"startTime", "latestTime"}));
    ASSERT_TRUE(isNumber(d, "startTime"));
    ASSERT_TRUE(isNumber(d, "endTime"));
    ASSERT_TRUE(isNumber(d, "writeInterval"));
    EXPECT_GT(d.get<Real>("endTime"), d.get<Real>("startTime"));
    EXPECT_GT(d.get<Real>("writeInterval"), 0.0);
    const int precision = d.get<int>("timePrecision");
    EXPECT_GE(precision, 1);
    EXPECT_LE(precision, 17);

    // Every function object is a dictionary naming a registered model; all four are documented.
    const Dictionary& functions = d.subDict("functions");
    std::set<std::string> types;
    for (const std::string& name : functions.keys()) {
        const Dictionary* f = functions.findSubDict(name);
        ASSERT_NE(f, nullptr) << "functions/" << name << " is not a dictionary";
        const std::string type = f->get<std::string>("type");
        EXPECT_TRUE(sph::FunctionObject::registry().contains(type)) << "functions/" << name << ": " << type;
        types.insert(type);
    }
    EXPECT_EQ(types, (std::set<std::string>{"surgeFront", "columnHeight", "energy", "probes"}));
}

// ---- system/sphSchemes --------------------------------------------------------------------------

TEST(CaseDicts, SphSchemes)
{
    const Dictionary d = readDict("sphSchemes");
    const Dictionary& kernel = d.subDict("kernel");
    const std::string kernelType = kernel.get<std::string>("type");
    EXPECT_TRUE(sph::Kernel::registry().contains(kernelType)) << kernelType;
    EXPECT_GT(kernel.get<Real>("hOverDx"), 0.0);
    for (int dim : {1, 2, 3}) EXPECT_NO_THROW(sph::Kernel::New(kernel, dim)) << dim << "D";

    const Dictionary& correction = d.subDict("correction");
    const std::string correctionType = correction.get<std::string>("type");
    EXPECT_TRUE(sph::Correction::registry().contains(correctionType)) << correctionType;
    EXPECT_NO_THROW(sph::Correction::New(correction)); // also rejects unknown keys in it

    for (const std::string& t : d.get<std::vector<std::string>>("correctedTerms")) {
        EXPECT_TRUE(t == "divergence" || t == "densityGradient" || t == "pressureGradient") << t;
    }
    const Dictionary& diffusion = d.subDict("densityDiffusion");
    EXPECT_NO_THROW(diffusion.getChoice("type", {"none", "deltaSPH", "molteniColagrossi"}));
    EXPECT_GE(diffusion.get<Real>("delta"), 0.0);
    EXPECT_GE(d.subDict("artificialViscosity").get<Real>("alpha"), 0.0);

    // Every model named in the comments' lists of choices is registered.
    const std::string text = readText(caseDicts / "sphSchemes");
    for (const char* k : {"cubicSpline", "quinticSpline", "wendlandC2", "wendlandC4", "gaussian"}) {
        EXPECT_TRUE(sph::Kernel::registry().contains(k)) << k;
        EXPECT_NE(text.find(k), std::string::npos) << "kernel " << k << " is not documented";
    }
    // libsph's own corrections (other tests of this executable register more).
    std::size_t builtIn = 0;
    for (const sph::ModelInfo& m : sph::Correction::registry().models()) {
        if (m.origin != "libsph") continue;
        ++builtIn;
        EXPECT_NE(text.find(m.key), std::string::npos) << "correction " << m.key << " is not documented";
    }
    EXPECT_GE(builtIn, 9u);
}

// ---- system/sphSolution -------------------------------------------------------------------------

TEST(CaseDicts, SphSolution)
{
    const Dictionary d = readDict("sphSolution");
    const Dictionary& timeStep = d.subDict("timeStep");
    for (const char* key : {"cfl", "viscousNumber", "forceNumber"}) {
        ASSERT_TRUE(isNumber(timeStep, key)) << key;
        EXPECT_GT(timeStep.get<Real>(key), 0.0) << key;
    }
    const Dictionary& guards = d.subDict("guards");
    ASSERT_TRUE(isNumber(guards, "minDeltaT"));
    EXPECT_GT(guards.get<Real>("minDeltaT"), 0.0);
    ASSERT_TRUE(isNumberList(guards, "density", 2));
    const auto band = guards.get<std::vector<Real>>("density");
    EXPECT_LT(band[0], 1.0);
    EXPECT_GT(band[1], 1.0);
    const Dictionary& domain = guards.subDict("domain");
    EXPECT_TRUE(isNumberList(domain, "min", 2));
    EXPECT_TRUE(isNumberList(domain, "max", 2));
}

// ---- constant/physicalProperties and constant/g ---------------------------------------------------

TEST(CaseDicts, PhysicalPropertiesAndGravity)
{
    const Dictionary d = readDict("physicalProperties");
    ASSERT_TRUE(isNumber(d, "rho0"));
    EXPECT_GT(d.get<Real>("rho0"), 0.0);
    EXPECT_GE(d.get<Real>("mu"), 0.0);
    const Dictionary& eos = d.subDict("equationOfState");
    EXPECT_TRUE(sph::EquationOfState::registry().contains(eos.get<std::string>("type")));
    const auto model = sph::EquationOfState::New(eos, d.get<Real>("rho0"));
    EXPECT_DOUBLE_EQ(model->c0(), 44.3);
    EXPECT_NEAR(model->pressure(d.get<Real>("rho0")), 0.0, 1e-9);

    const Dictionary g = readDict("g");
    ASSERT_TRUE(isNumberList(g, "value", 2));
    EXPECT_LT(g.get<sph::Vec<2>>("value")[1], 0.0);
}

// ---- system/particleDict ------------------------------------------------------------------------

TEST(CaseDicts, ParticleDict)
{
    const Dictionary d = readDict("particleDict");
    EXPECT_EQ(d.get<int>("dimension"), 2);
    ASSERT_TRUE(isNumber(d, "dx"));
    EXPECT_GT(d.get<Real>("dx"), 0.0);
    EXPECT_NE(d.findSubDict("fluid"), nullptr);
}

// ---- the flow files together: the dam break as damBreakFoam checks it ----------------------------

TEST(CaseDicts, FlowFilesAreAValidDamBreakWithNoUnreadKeyword)
{
    TempCase tmp;
    for (const char* name : {"controlDict", "sphSchemes", "sphSolution", "particleDict",
                             "physicalProperties", "g"}) {
        tmp.copy(name);
    }
    sph::Case c(tmp.root());

    // What runFlow does before its first step (libsph/src/physics/FlowRun.cpp).
    const sph::TimeControl time(c);
    EXPECT_DOUBLE_EQ(time.endTime(), 2.0);
    EXPECT_EQ(sph::caseDimensionOf(c), 2);
    sph::FluidSystem<2> s;
    s.gravity = c.dict("constant/g").get<sph::Vec<2>>("value");
    sph::generateParticles<2>(c.dict("system/particleDict"), c.dict("constant/physicalProperties"), s);
    EXPECT_EQ(s.fluid.size(), 5000u);
    EXPECT_GT(s.wall.size(), 0u);
    c.dict("constant/g").get<std::vector<Real>>("value");
    c.dict("constant/g").checkUnknownKeys({"dimensions"});

    sph::WcsphSolver<2> solver(c, s);
    EXPECT_EQ(solver.correction().type(), c.dict("system/sphSchemes").subDict("correction").get<std::string>("type"));
    const sph::WcsphSettings& st = solver.settings();
    EXPECT_DOUBLE_EQ(st.densityMin, 0.7);
    EXPECT_DOUBLE_EQ(st.densityMax, 1.3);
    EXPECT_EQ(st.splashNeighbours, 6);
    EXPECT_TRUE(st.hasDomain);
    EXPECT_DOUBLE_EQ(st.alpha, 0.02);

    sph::FunctionObjectContext ctx;
    ctx.caseRoot = c.root();
    ctx.startTime = 0.0;
    ctx.startTimeName = time.timeName(0.0);
    ctx.dimension = 2;
    const auto functions = sph::FunctionObject::New(c.controlDict().subDict("functions"), ctx);
    EXPECT_EQ(functions.size(), 4u);

    // No keyword of the flow files is left unread (a misspelt or stale annotated entry).
    EXPECT_NO_THROW(c.controlDict().checkUnknownKeys({"application", "libs", "functions"}));
    EXPECT_NO_THROW(c.dict("system/sphSchemes").checkUnknownKeys({}));
    EXPECT_NO_THROW(c.dict("constant/physicalProperties").checkUnknownKeys({}));
    EXPECT_NO_THROW(c.dict("system/sphSolution").checkUnknownKeys({}));

    // The initial state evaluates (the correction works on the real particles).
    solver.initialise(false);
    const sph::StepReport rep = solver.stableStep();
    EXPECT_GT(rep.dt, st.minDeltaT);
    for (auto& fo : functions) EXPECT_NO_THROW(fo->execute(s));
}

// ---- system/consistencyDict ---------------------------------------------------------------------

TEST(CaseDicts, ConsistencyDictIsThePapers1DCase)
{
    const Dictionary d = readDict("consistencyDict");

    const Dictionary& distributions = d.subDict("distributions");
    ASSERT_FALSE(distributions.keys().empty());
    for (const std::string& name : distributions.keys()) {
        SCOPED_TRACE("distributions/" + name);
        const Dictionary* dist = distributions.findSubDict(name);
        ASSERT_NE(dist, nullptr);
        EXPECT_NO_THROW(dist->getChoice("type", {"uniform", "geometric", "jittered"}));
        EXPECT_EQ(dist->get<int>("dimension"), 1);
    }
    const auto hFactors = d.get<std::vector<Real>>("hFactors");
    EXPECT_EQ(hFactors, (std::vector<Real>{1.0, 1.2}));

    const Dictionary& disc = d.subDict("discontinuity");
    EXPECT_EQ(disc.get<std::string>("type"), "plane");
    EXPECT_TRUE(isNumberList(disc, "point", 1));
    EXPECT_TRUE(isNumberList(disc, "normal", 1));

    const Dictionary& functions = d.subDict("functions");
    ASSERT_FALSE(functions.keys().empty());
    for (const std::string& name : functions.keys()) {
        const Dictionary* f = functions.findSubDict(name);
        ASSERT_NE(f, nullptr) << name;
        EXPECT_NO_THROW(f->getChoice("type", {"piecewiseConstant", "piecewiseLinear", "polynomial", "sin"}))
            << name;
    }

    // Every method is a registered correction or an entry of `corrections`, and builds (with
    // the case's discontinuity where it needs one, as consistencyTest hands it over).
    const Dictionary* corrections = d.findSubDict("corrections");
    const auto methods = d.get<std::vector<std::string>>("methods");
    EXPECT_EQ(methods.size(), 7u);
    const std::string discText = "{ type plane; point (0.5); normal (1); }";
    for (const std::string& m : methods) {
        SCOPED_TRACE("method " + m);
        const Dictionary* own = corrections ? corrections->findSubDict(m) : nullptr;
        Dictionary dict = own ? *own : Dictionary::parse("type " + m + ";", "methods/" + m);
        EXPECT_TRUE(sph::Correction::registry().contains(dict.get<std::string>("type")));
        if (!dict.found("discontinuity")) {
            bool needs = false;
            try {
                sph::Correction::New(Dictionary(dict));
            } catch (const sph::Error&) {
                needs = true;
            }
            if (needs) dict.set("discontinuity", discText, {"test", 0});
        }
        EXPECT_NO_THROW(sph::Correction::New(dict));
    }
    if (corrections) {
        for (const std::string& name : corrections->keys()) {
            EXPECT_NE(std::find(methods.begin(), methods.end(), name), methods.end())
                << "corrections/" << name << " is not a method";
        }
    }
}
