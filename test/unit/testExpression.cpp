// Number-or-formula fields: values against closed forms, numbers bit-identical to get<Real>,
// repeated evaluation, copies independent of their original, and every error naming the file,
// the line, the entry and the character of the formula.
#include "sph/core/Expression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <set>
#include <sstream>
#include <type_traits>

using namespace sph;

namespace {

const char* const file = "system/particleDict";
const Real pi = 3.14159265358979323846;

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "<no error>";
}

// Entry `key value;` on line 4 of a dictionary, so that a wrong line in a message shows.
Dictionary onLine4(const std::string& key, const std::string& value)
{
    return Dictionary::parse("// header\ndx 0.01;\n\n" + key + " " + value + ";\nend 1;\n", file);
}

ScalarExpression scalar(const std::string& value) { return ScalarExpression(onLine4("f", value), "f"); }

std::string scalarError(const std::string& value)
{
    return errorOf([&] { scalar(value); });
}

} // namespace

// ---- values ---------------------------------------------------------------------------------

TEST(Expression, PolynomialsAreExactAtSeveralPoints)
{
    const auto f = scalar("\"1 + 2*x - 3*y^2 + x*y*z + 0.5*z^3\"");
    EXPECT_FALSE(f.isConstant());
    for (const Vec<3>& p : {Vec<3>(0, 0, 0), Vec<3>(1, 2, 3), Vec<3>(-0.25, 0.5, 0.125), Vec<3>(3.5, -1.5, 2)}) {
        const Real x = p[0], y = p[1], z = p[2];
        const Real exact = 1 + 2 * x - 3 * y * y + x * y * z + 0.5 * z * z * z;
        EXPECT_NEAR(f(p), exact, 1e-14 * std::max(1.0, std::abs(exact))) << p.transpose();
        EXPECT_EQ(f(x, y, z), f(p));
    }
}

TEST(Expression, FunctionsMatchTheStandardLibrary)
{
    const auto f = scalar("\"sin(2*pi*x)*cos(2*pi*y) + exp(z) + sqrt(abs(x)) + ln(2+y) + log10(3+z)\"");
    for (const Vec<3>& p : {Vec<3>(0.1, 0.2, 0.3), Vec<3>(-0.7, 0.45, 1.5), Vec<3>(2.25, -1.2, -0.5)}) {
        const Real x = p[0], y = p[1], z = p[2];
        const Real exact = std::sin(2 * pi * x) * std::cos(2 * pi * y) + std::exp(z) + std::sqrt(std::abs(x))
                           + std::log(2 + y) + std::log10(3 + z);
        EXPECT_NEAR(f(p), exact, 1e-14 * std::abs(exact)) << p.transpose();
    }
}

TEST(Expression, ConstantsPiAndEAreTheDoubles)
{
    const auto p = scalar("\"pi\"");
    const auto e = scalar("\"e\"");
    EXPECT_TRUE(p.isConstant());
    EXPECT_EQ(p(0.3, 0.1, 0.2), 3.141592653589793);
    EXPECT_EQ(p(0.3, 0.1, 0.2), std::acos(-1.0));
    EXPECT_EQ(e(0, 0, 0), std::exp(1.0));
    EXPECT_NEAR(scalar("\"cos(pi)\"")(0, 0, 0), -1.0, 1e-15);
}

TEST(Expression, FormulaWithoutCoordinatesIsConstant)
{
    const auto f = scalar("\"0.25*1000*(cos(4*pi) + 1)\"");
    EXPECT_TRUE(f.isConstant());
    EXPECT_NEAR(f(0.7, -3, 2), 500.0, 1e-12);
    EXPECT_EQ(f(0.7, -3, 2), f(0, 0, 0));
    EXPECT_FALSE(scalar("\"0*x\"").isConstant()); // uses x, even if the value does not change
}

TEST(Expression, ConditionalsAndComparisons)
{
    const auto f = scalar("\"x < 0.5 ? 1 : (y >= 2 && z != 0 ? 2 : 3)\"");
    EXPECT_EQ(f(0.2, 0, 0), 1.0);
    EXPECT_EQ(f(0.7, 2, 1), 2.0);
    EXPECT_EQ(f(0.7, 2, 0), 3.0);
    EXPECT_EQ(f(0.7, 1, 1), 3.0);
    EXPECT_EQ(scalar("\"x == 0.5\"")(0.5), 1.0);
}

TEST(Expression, UnusedCoordinatesAreZero)
{
    const auto f = scalar("\"1 + x + 10*y + 100*z\"");
    EXPECT_EQ(f(Vec<1>(2.0)), 3.0);
    EXPECT_EQ(f(Vec<2>(2.0, 3.0)), 33.0);
    EXPECT_EQ(f(Vec<3>(2.0, 3.0, 4.0)), 433.0);
    EXPECT_EQ(f(2.0), 3.0);
}

TEST(Expression, NumbersAreBitIdenticalToGetReal)
{
    for (const char* token : {"0.1", "1e-3", "-9.81", "0.3333333333333333", "6.02214076e23", "1000", "-0",
                              "2.2250738585072014e-308", "0.30000000000000004"}) {
        const Dictionary d = onLine4("f", token);
        const ScalarExpression f(d, "f");
        EXPECT_TRUE(f.isConstant()) << token;
        const Real expected = d.get<Real>("f");
        const Real got = f(0.5, 0.5, 0.5);
        EXPECT_EQ(std::memcmp(&expected, &got, sizeof(Real)), 0) << token; // bits, so -0 is not 0
        EXPECT_EQ(std::signbit(got), std::signbit(expected)) << token;
        EXPECT_EQ(got, expected) << token;
        EXPECT_EQ(f.text(), token);
    }
}

TEST(Expression, VectorOfNumbersIsBitIdenticalToGetVec)
{
    const Dictionary d = onLine4("velocity", "(0.1 -9.81 1e-7)");
    const VectorExpression<3> v(d, "velocity");
    EXPECT_TRUE(v.isConstant());
    const Vec<3> expected = d.get<Vec<3>>("velocity");
    const Vec<3> got = v(Vec<3>(0.3, 0.4, 0.5));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(got[i], expected[i]);
}

TEST(Expression, TaylorGreenVelocityAndPressureOverManyPoints)
{
    const Dictionary d = Dictionary::parse(R"dict(
velocity ("sin(2*pi*x)*cos(2*pi*y)"
          "-cos(2*pi*x)*sin(2*pi*y)");
pressure "0.25*1000*(cos(4*pi*x)+cos(4*pi*y))";
)dict",
                                           file);
    const VectorExpression<2> u(d, "velocity");
    const ScalarExpression p(d, "pressure");
    EXPECT_FALSE(u.isConstant());
    EXPECT_FALSE(p.isConstant());
    Real maxError = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        // A deterministic scatter over [-1, 2]^2, so no two consecutive points are alike.
        const Vec<2> x(-1 + 3 * std::fmod(i * 0.6180339887498949, 1.0), -1 + 3 * std::fmod(i * 0.7548776662466927, 1.0));
        const Vec<2> v = u(x);
        const Real a = 2 * pi * x[0], b = 2 * pi * x[1];
        maxError = std::max({maxError, std::abs(v[0] - std::sin(a) * std::cos(b)),
                             std::abs(v[1] + std::cos(a) * std::sin(b)),
                             std::abs(p(x) - 0.25 * 1000 * (std::cos(2 * a) + std::cos(2 * b))) / 1000});
    }
    EXPECT_LT(maxError, 1e-13);
}

TEST(Expression, MixedNumbersAndFormulasInOneVector)
{
    const Dictionary d = onLine4("velocity", "(\"x*y\" 2.5 \"-z\")");
    const VectorExpression<3> v(d, "velocity");
    EXPECT_FALSE(v.isConstant());
    EXPECT_TRUE(v.component(1).isConstant());
    EXPECT_EQ(v(Vec<3>(3, 4, 5)), Vec<3>(12, 2.5, -5));
    EXPECT_EQ(v.component(0).text(), "x*y");
}

// ---- copies and moves -----------------------------------------------------------------------

TEST(Expression, CopiesAndMovesEvaluateIndependently)
{
    static_assert(std::is_copy_constructible_v<ScalarExpression> && std::is_nothrow_move_constructible_v<ScalarExpression>);
    std::vector<ScalarExpression> fs;
    {
        auto original = std::make_unique<ScalarExpression>(scalar("\"x + 2*y + 3*z\""));
        ScalarExpression copy(*original);
        ScalarExpression assigned = scalar("7");
        assigned = *original;
        EXPECT_FALSE(assigned.isConstant());
        EXPECT_EQ((*original)(1, 1, 1), 6.0);
        EXPECT_EQ(copy(2, 0, 0), 2.0);     // not the original's variables (1, 1, 1)
        EXPECT_EQ((*original)(0, 0, 1), 3.0);
        EXPECT_EQ(assigned(0, 1, 0), 2.0);
        fs.push_back(std::move(copy));
        fs.push_back(*original);
        original.reset(); // the copies must not read its freed variables
        for (int i = 0; i < 100; ++i) fs.push_back(fs.back()); // reallocations move the elements
        fs.push_back(std::move(assigned));
    }
    for (std::size_t i = 0; i < fs.size(); ++i) {
        EXPECT_EQ(fs[i](1, 2, 3), 14.0) << i;
        EXPECT_EQ(fs[i](Real(i), 0, 0), Real(i)) << i;
    }
    ScalarExpression self = scalar("\"x\"");
    const ScalarExpression& alias = self;
    self = alias;
    EXPECT_EQ(self(4), 4.0);
    VectorExpression<2> v(onLine4("v", "(\"x\" \"y\")"), "v");
    const VectorExpression<2> w = v;
    v = VectorExpression<2>(onLine4("v", "(\"2*x\" \"2*y\")"), "v");
    EXPECT_EQ(w(Vec<2>(1, 2)), Vec<2>(1, 2));
    EXPECT_EQ(v(Vec<2>(1, 2)), Vec<2>(2, 4));
}

TEST(Expression, MarksTheEntryAsRead)
{
    const Dictionary d = onLine4("velocity", "(\"x\" 0)");
    const VectorExpression<2> v(d, "velocity");
    (void)d.get<Real>("dx");
    (void)d.get<Real>("end");
    EXPECT_NO_THROW(d.checkUnknownKeys());
}

// ---- errors ---------------------------------------------------------------------------------

// Every message names the file, the line and the entry.
void expectLocated(const std::string& m, const std::string& entry, int line = 4)
{
    EXPECT_NE(m.find(std::string(file) + " line " + std::to_string(line)), std::string::npos) << m;
    EXPECT_NE(m.find("entry '" + entry + "'"), std::string::npos) << m;
}

TEST(ExpressionErrors, UnknownVariableGivesItsPositionAndTheValidNames)
{
    const std::string m = scalarError("\"sin(2*pi*xx)\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Unknown variable 'xx'"), std::string::npos) << m;
    EXPECT_NE(m.find("at character 10 of formula \"sin(2*pi*xx)\""), std::string::npos) << m;
    EXPECT_NE(m.find("variables: x y z"), std::string::npos) << m;
    EXPECT_NE(m.find("constants: pi e"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'x'?"), std::string::npos) << m;
    // muparser's own constants are not accepted: the valid names are exactly those listed.
    EXPECT_NE(scalarError("\"_pi\"").find("Unknown variable '_pi'"), std::string::npos);
}

TEST(ExpressionErrors, UnknownFunctionListsTheBuiltInOnes)
{
    const std::string m = scalarError("\"1 + sinn(x)\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Unknown function 'sinn' at character 5 of formula \"1 + sinn(x)\""), std::string::npos) << m;
    const std::size_t from = m.find("functions: ");
    ASSERT_NE(from, std::string::npos) << m;
    std::istringstream list(m.substr(from + 11, m.find(';', from) - from - 11));
    std::set<std::string> listed;
    for (std::string w; list >> w;) listed.insert(w);
    for (const char* f : {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp", "ln",
                          "log", "log10", "log2", "sqrt", "abs", "sign", "rint", "min", "max", "sum", "avg"}) {
        EXPECT_EQ(listed.count(f), 1u) << f << " in " << m;
    }
    EXPECT_EQ(listed.count("x"), 0u) << m;
    EXPECT_NE(m.find("did you mean 'sin'?"), std::string::npos) << m; // not 'sign', as near
    const std::string hint = scalarError("\"sine(x)\"");
    EXPECT_NE(hint.find("did you mean 'sin'?"), std::string::npos) << hint;
}

TEST(ExpressionErrors, SpaceBeforeParenthesisIsExplained)
{
    const std::string m = scalarError("\"sin (x)\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Function 'sin' must be followed directly by '('"), std::string::npos) << m;
}

TEST(ExpressionErrors, SyntaxErrorsGiveThePosition)
{
    std::string m = scalarError("\"sin(x\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Syntax error (missing parenthesis) at the end of formula \"sin(x\""), std::string::npos) << m;

    m = scalarError("\"x**2\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Syntax error (unexpected operator \"*\") at character 3"), std::string::npos) << m;

    m = scalarError("\"2*x $ y\"");
    EXPECT_NE(m.find("Unexpected character '$' at character 5"), std::string::npos) << m;
    m = scalarError("\"2e*x\"");
    EXPECT_NE(m.find("Unreadable number '2e' at character 1"), std::string::npos) << m;

    m = scalarError("\"x y\"");
    EXPECT_NE(m.find("at character 3"), std::string::npos) << m;
    EXPECT_EQ(m.find("position"), std::string::npos) << "muparser's 0-based position leaked: " << m;

    m = scalarError("\"\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Empty formula"), std::string::npos) << m;
}

TEST(ExpressionErrors, AssignmentAndSeveralValuesAreRefused)
{
    std::string m = scalarError("\"x = 3\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Assignment '=' at character 3"), std::string::npos) << m;
    EXPECT_NO_THROW(scalar("\"(x <= 1) + (x >= 1) + (x == 1) + (x != 1)\""));

    m = scalarError("\"1, x\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("Several values at character 2"), std::string::npos) << m;
    EXPECT_EQ(scalar("\"max(x, 2)\"")(1), 2.0);
}

TEST(ExpressionErrors, NonFiniteValuesNameThePoint)
{
    std::string m = scalarError("\"1/0\"");
    expectLocated(m, "f");
    EXPECT_NE(m.find("inf"), std::string::npos) << m;

    const auto f = scalar("\"sqrt(x)\"");
    EXPECT_EQ(f(4), 2.0);
    m = errorOf([&] { f(-1, 0.5, 0); });
    expectLocated(m, "f");
    EXPECT_NE(m.find("gives nan at (x y z) = (-1 0.5 0)"), std::string::npos) << m;
}

TEST(ExpressionErrors, FormulaErrorInAVectorNamesItsLineAndComponent)
{
    const Dictionary d = Dictionary::parse("// header\n\nvelocity (\"sin(2*pi*x)*cos(2*pi*y)\"\n"
                                           "          \"-cos(2*pi*x)*sin(2*pi*yy)\");\n",
                                           file);
    const std::string m = errorOf([&] { VectorExpression<2>(d, "velocity"); });
    expectLocated(m, "velocity", 4);
    EXPECT_NE(m.find("component 2"), std::string::npos) << m;
    EXPECT_NE(m.find("Unknown variable 'yy' at character 23"), std::string::npos) << m;
}

TEST(ExpressionErrors, WrongNumberOfComponents)
{
    const Dictionary d = onLine4("velocity", "(1 \"x\" 0)");
    const std::string m = errorOf([&] { VectorExpression<2>(d, "velocity"); });
    expectLocated(m, "velocity");
    EXPECT_NE(m.find("Wrong number of components"), std::string::npos) << m;
    EXPECT_NE(m.find("expected 2 (x y)"), std::string::npos) << m;
    EXPECT_NE(m.find("found 3"), std::string::npos) << m;

    const std::string scalarGiven = errorOf([] { VectorExpression<3>(onLine4("velocity", "\"x\""), "velocity"); });
    EXPECT_NE(scalarGiven.find(std::string(file) + " line 4"), std::string::npos) << scalarGiven;
    EXPECT_NE(scalarGiven.find("a vector of 3 components"), std::string::npos) << scalarGiven;
}

TEST(ExpressionErrors, ItemsThatAreNeitherNumbersNorStrings)
{
    for (const char* value : {"(1 2)", "abc", "{ a 1; }"}) {
        const std::string m = scalarError(value);
        EXPECT_NE(m.find(std::string(file) + " line 4"), std::string::npos) << m;
        EXPECT_NE(m.find("'f'"), std::string::npos) << m;
        EXPECT_NE(m.find("a number or a formula in double quotes"), std::string::npos) << m;
    }
    // An unquoted formula splits into several items: the message says how to write it.
    std::string m = scalarError("sin(x)");
    EXPECT_NE(m.find("a formula in double quotes"), std::string::npos) << m;

    m = errorOf([] { VectorExpression<2>(onLine4("velocity", "((1 2) 0)"), "velocity"); });
    EXPECT_NE(m.find(std::string(file) + " line 4"), std::string::npos) << m;
    EXPECT_NE(m.find("'velocity'"), std::string::npos) << m;
    EXPECT_NE(m.find("component 1"), std::string::npos) << m;
    EXPECT_NE(m.find("found list '(1 2)'"), std::string::npos) << m;
}

TEST(ExpressionErrors, MissingEntryIsTheDictionarysError)
{
    const std::string m = scalarError("1");
    EXPECT_EQ(m, "<no error>");
    const std::string missing = errorOf([] { ScalarExpression(onLine4("f", "1"), "g"); });
    EXPECT_NE(missing.find("Missing entry 'g'"), std::string::npos) << missing;
}
