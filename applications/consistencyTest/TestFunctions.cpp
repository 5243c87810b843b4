// Test fields of consistencyTest (see TestFunctions.hpp for the types and their keywords).
#include "TestFunctions.hpp"

#include <array>
#include <cmath>

namespace sph::consistency {

namespace {

constexpr Real pi = 3.14159265358979323846;

class PiecewiseConstant : public TestFunction {
public:
    PiecewiseConstant(const Dictionary& d, const Plane& jump)
        : jump_(jump), left_(d.getOrDefault<Real>("leftValue", 1.0)),
          right_(d.getOrDefault<Real>("rightValue", 2.0))
    {
    }
    Real value(const Vec3& x) const override { return jump_.inFront(x) ? right_ : left_; }
    Vec3 gradient(const Vec3&) const override { return Vec3::Zero(); }

private:
    Plane jump_;
    Real left_, right_;
};

class PiecewiseLinear : public TestFunction {
public:
    PiecewiseLinear(const Dictionary& d, const Plane& jump)
        : jump_(jump), leftValue_(d.getOrDefault<Real>("leftValue", 0.0)),
          rightValue_(d.getOrDefault<Real>("rightValue", 0.0)),
          leftGradient_(readVec3(d, "leftGradient", Vec3::UnitX())),
          rightGradient_(readVec3(d, "rightGradient", 2.0 * Vec3::UnitX()))
    {
    }
    Real value(const Vec3& x) const override
    {
        return jump_.inFront(x) ? rightValue_ + rightGradient_.dot(x)
                                : leftValue_ + leftGradient_.dot(x);
    }
    Vec3 gradient(const Vec3& x) const override
    {
        return jump_.inFront(x) ? rightGradient_ : leftGradient_;
    }

private:
    Plane jump_;
    Real leftValue_, rightValue_;
    Vec3 leftGradient_, rightGradient_;
};

class Polynomial : public TestFunction {
public:
    explicit Polynomial(const Dictionary& d)
    {
        const auto terms = d.get<std::vector<std::vector<Real>>>("terms");
        if (terms.empty()) d.error("terms", "A polynomial needs at least one term");
        for (const auto& t : terms) {
            if (t.size() < 2 || t.size() > 4) {
                d.error("terms", "Each polynomial term is (coefficient px [py [pz]])",
                        "got a term of " + std::to_string(t.size()) + " numbers");
            }
            Term term{t[0], {0, 0, 0}};
            for (std::size_t a = 1; a < t.size(); ++a) {
                if (!(t[a] >= 0.0) || t[a] != std::floor(t[a]) || t[a] > 64.0) {
                    d.error("terms", "Polynomial exponents must be integers from 0 to 64");
                }
                term.power[a - 1] = int(t[a]);
            }
            terms_.push_back(term);
        }
    }
    Real value(const Vec3& x) const override
    {
        Real f = 0.0;
        for (const Term& t : terms_) f += t.c * monomial(x, t.power);
        return f;
    }
    Vec3 gradient(const Vec3& x) const override
    {
        Vec3 g = Vec3::Zero();
        for (const Term& t : terms_) {
            for (int a = 0; a < 3; ++a) {
                if (t.power[a] == 0) continue;
                auto p = t.power;
                --p[a];
                g[a] += t.c * t.power[a] * monomial(x, p);
            }
        }
        return g;
    }

private:
    struct Term {
        Real c;
        std::array<int, 3> power;
    };
    // Integer powers by multiplication: 0^0 = 1, and exact for the small powers of the tests.
    static Real monomial(const Vec3& x, const std::array<int, 3>& p)
    {
        Real m = 1.0;
        for (int a = 0; a < 3; ++a) {
            for (int k = 0; k < p[a]; ++k) m *= x[a];
        }
        return m;
    }
    std::vector<Term> terms_;
};

class Sin : public TestFunction {
public:
    explicit Sin(const Dictionary& d) : amplitude_(d.getOrDefault<Real>("amplitude", 1.0))
    {
        k_ = d.get<std::vector<Real>>("wavenumber");
        if (k_.empty() || k_.size() > 3) d.error("wavenumber", "wavenumber needs 1 to 3 numbers");
        phase_ = d.getOrDefault<std::vector<Real>>("phase", std::vector<Real>(k_.size(), 0.0));
        if (phase_.size() != k_.size()) {
            d.error("phase", "phase needs as many numbers as wavenumber",
                    std::to_string(k_.size()) + " here");
        }
    }
    Real value(const Vec3& x) const override
    {
        Real f = amplitude_;
        for (std::size_t a = 0; a < k_.size(); ++a) f *= std::sin(arg(x, a));
        return f;
    }
    Vec3 gradient(const Vec3& x) const override
    {
        Vec3 g = Vec3::Zero();
        for (std::size_t a = 0; a < k_.size(); ++a) {
            Real ga = amplitude_ * 2.0 * pi * k_[a] * std::cos(arg(x, a));
            for (std::size_t b = 0; b < k_.size(); ++b) {
                if (b != a) ga *= std::sin(arg(x, b));
            }
            g[int(a)] = ga;
        }
        return g;
    }

private:
    Real arg(const Vec3& x, std::size_t a) const { return 2.0 * pi * (k_[a] * x[int(a)] + phase_[a]); }
    Real amplitude_;
    std::vector<Real> k_, phase_;
};

} // namespace

Vec3 readVec3(const Dictionary& dict, const std::string& key)
{
    const auto v = dict.get<std::vector<Real>>(key);
    if (v.empty() || v.size() > 3) {
        dict.error(key, "'" + key + "' needs 1 to 3 numbers (missing ones are 0)",
                   "got " + std::to_string(v.size()));
    }
    Vec3 x = Vec3::Zero();
    for (std::size_t a = 0; a < v.size(); ++a) x[int(a)] = v[a];
    return x;
}

Vec3 readVec3(const Dictionary& dict, const std::string& key, const Vec3& deflt)
{
    return dict.found(key) ? readVec3(dict, key) : deflt;
}

const std::vector<std::string>& TestFunction::types()
{
    static const std::vector<std::string> t{"piecewiseConstant", "piecewiseLinear", "polynomial",
                                            "sin"};
    return t;
}

std::unique_ptr<TestFunction> TestFunction::New(const Dictionary& dict,
                                                const std::optional<Plane>& jump)
{
    const std::string type = dict.getChoice("type", types());
    std::unique_ptr<TestFunction> f;
    if (type == "piecewiseConstant" || type == "piecewiseLinear") {
        if (!jump) {
            dict.error("type", "A " + type + " function needs the case's discontinuity",
                       "add discontinuity { type plane; point (...); normal (...); } to "
                       "system/consistencyDict");
        }
        if (type == "piecewiseConstant") f = std::make_unique<PiecewiseConstant>(dict, *jump);
        else f = std::make_unique<PiecewiseLinear>(dict, *jump);
    } else if (type == "polynomial") {
        f = std::make_unique<Polynomial>(dict);
    } else {
        f = std::make_unique<Sin>(dict);
    }
    dict.checkUnknownKeys({"type"});
    return f;
}

} // namespace sph::consistency
