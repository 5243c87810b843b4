// Number-or-formula fields (see Expression.hpp for the syntax). muparser compiles a formula to
// bytecode that reads x, y, z through pointers, so each parser lives in a heap Impl whose address
// never changes; a copy builds a new parser rather than copying one (a copied mu::Parser would
// still read the original's variables).
#include "sph/core/Expression.hpp"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <regex>
#include <sstream>

namespace sph {

namespace {

const std::vector<std::string> variableNames{"x", "y", "z"};
// The only constants: muparser's own _pi and _e are removed so that the names are those above.
const std::vector<std::pair<std::string, Real>> constants{{"pi", 3.14159265358979323846},
                                                          {"e", 2.71828182845904523536}};

std::string joined(const std::vector<std::string>& words)
{
    std::string s;
    for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
    return s;
}

std::vector<std::string> constantNames()
{
    std::vector<std::string> names;
    for (const auto& c : constants) names.push_back(c.first);
    return names;
}

std::vector<std::string> functionNames(const mu::Parser& p)
{
    std::vector<std::string> names;
    for (const auto& f : p.GetFunDef()) names.push_back(f.first);
    return names;
}

bool contains(const std::vector<std::string>& v, const std::string& s)
{
    return std::find(v.begin(), v.end(), s) != v.end();
}

bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// "at character 10 of formula "..."": 1-based, counted in the formula as written in the quotes.
std::string at(const std::string& formula, long pos)
{
    const std::string quoted = "formula \"" + formula + "\"";
    if (pos < 0) return "in " + quoted;
    if (std::size_t(pos) >= formula.size()) return "at the end of " + quoted;
    return "at character " + std::to_string(pos + 1) + " of " + quoted;
}

[[noreturn]] void fail(const std::string& what, const std::string& formula, long pos, const std::string& where,
                       const std::string& detail = {})
{
    throw Error(what + " " + at(formula, pos) + " in " + where + (detail.empty() ? "" : "; " + detail));
}

// muparser's message without its own 0-based position, which would contradict ours.
std::string plainMessage(const mu::ParserError& e)
{
    static const std::regex position(R"(\s*(found\s+)?at (expression )?position \d+\.?)");
    std::string m = std::regex_replace(e.GetMsg(), position, "");
    while (!m.empty() && (m.back() == '.' || m.back() == ' ')) m.pop_back();
    if (!m.empty()) m[0] = char(std::tolower(static_cast<unsigned char>(m[0])));
    return m;
}

// Turns muparser's error into ours: an unknown name gets the list of valid ones.
[[noreturn]] void rethrow(const mu::ParserError& e, const std::string& formula, const std::string& where)
{
    const long pos = e.GetPos();
    if (e.GetCode() == mu::ecEMPTY_EXPRESSION) {
        throw Error("Empty formula \"" + formula + "\" in " + where + "; write a number or a formula of x y z");
    }
    // muparser reports an unknown name, a stray character and a bad number alike, as a token.
    const bool token = e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && pos >= 0 && std::size_t(pos) < formula.size();
    if (!token) fail("Syntax error (" + plainMessage(e) + ")", formula, pos, where);
    const char c = formula[std::size_t(pos)];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
        std::string number = e.GetToken();
        while (!number.empty() && std::isspace(static_cast<unsigned char>(number.back()))) number.pop_back();
        fail("Unreadable number '" + number + "'", formula, pos, where);
    }
    if (!isNameChar(c)) fail(std::string("Unexpected character '") + c + "'", formula, pos, where);
    std::string name;
    for (std::size_t i = std::size_t(pos); i < formula.size() && isNameChar(formula[i]); ++i) name += formula[i];

    const std::size_t next = formula.find_first_not_of(" \t\n", std::size_t(pos) + name.size());
    const bool called = next != std::string::npos && formula[next] == '(';
    const auto functions = functionNames(mu::Parser()); // muparser's built-in ones
    if (contains(functions, name)) {
        fail("Function '" + name + "' must be followed directly by '('", formula, pos, where,
             "write " + name + "(...), without a space");
    }
    if (called) {
        // Among equally near names, prefer one that the name starts with: sinn -> sin, not sign.
        std::vector<std::string> hints = functions;
        std::stable_partition(hints.begin(), hints.end(), [&](const std::string& f) { return name.rfind(f, 0) == 0; });
        fail("Unknown function '" + name + "'", formula, pos, where,
             "functions: " + joined(functions) + didYouMean(name, hints));
    }
    std::vector<std::string> names = variableNames;
    for (const auto& c : constantNames()) names.push_back(c);
    fail("Unknown variable '" + name + "'", formula, pos, where,
         "variables: " + joined(variableNames) + ", constants: " + joined(constantNames()) + didYouMean(name, names));
}

// muparser's '=' assigns to a variable, which would change x, y or z in mid-formula.
long assignmentPosition(const std::string& f)
{
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] != '=') continue;
        const bool comparisonBefore = i > 0 && std::string("<>=!").find(f[i - 1]) != std::string::npos;
        const bool comparisonAfter = i + 1 < f.size() && f[i + 1] == '=';
        if (!comparisonBefore && !comparisonAfter) return long(i);
    }
    return -1;
}

// The first ',' outside any parentheses: muparser reads "1, 2" as two results.
long topLevelComma(const std::string& f)
{
    int depth = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] == '(') ++depth;
        else if (f[i] == ')') --depth;
        else if (f[i] == ',' && depth == 0) return long(i);
    }
    return -1;
}

std::string point(Real x, Real y, Real z)
{
    std::ostringstream s;
    s << std::setprecision(10) << "(" << x << " " << y << " " << z << ")";
    return s.str();
}

} // namespace

// ---- the parser and the variables it reads --------------------------------------------------

struct ScalarExpression::Impl {
    mu::Parser parser;
    double x = 0, y = 0, z = 0; // bound by address: Impl never moves (held by unique_ptr)
    std::string where;          // "system/particleDict line 4, entry 'velocity', component 1"

    // Throws mu::ParserError: muparser parses on the first Eval, so that is done here.
    Impl(const std::string& formula, std::string location) : where(std::move(location))
    {
        parser.DefineVar("x", &x);
        parser.DefineVar("y", &y);
        parser.DefineVar("z", &z);
        parser.ClearConst();
        for (const auto& c : constants) parser.DefineConst(c.first, c.second);
        parser.SetExpr(formula);
        parser.Eval();
    }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;
};

ScalarExpression::ScalarExpression(const Dictionary& d, const std::string& key)
    : ScalarExpression(detail::singleValue(d.entry(key), d, "a number or a formula in double quotes"), d, key)
{
}

ScalarExpression::ScalarExpression(const Value& item, const Dictionary& d, const std::string& key, int component)
{
    const std::string path = d.path().empty() ? key : d.path() + "/" + key;
    const std::string where = item.location.str() + ", entry '" + path + "'"
                              + (component > 0 ? ", component " + std::to_string(component) : "");
    text_ = item.text;
    if (item.kind == Value::Kind::Number) { // exactly Dictionary::get<Real>'s double
        constant_ = detail::toReal(item, d, key);
        return;
    }
    if (item.kind != Value::Kind::String) {
        detail::wrongType(item, d, key,
                          std::string("a number or a formula in double quotes")
                              + (component > 0 ? " as component " + std::to_string(component) : ""));
    }
    if (const long pos = assignmentPosition(text_); pos >= 0) {
        fail("Assignment '='", text_, pos, where, "to compare, write ==");
    }
    std::unique_ptr<Impl> impl;
    try {
        impl = std::make_unique<Impl>(text_, where);
        if (impl->parser.GetNumResults() != 1) {
            fail("Several values", text_, topLevelComma(text_), where, "a formula gives one value; ',' separates "
                                                                       "only the arguments of a function");
        }
        if (impl->parser.GetUsedVar().empty()) { // the same everywhere: evaluate once
            constant_ = impl->parser.Eval();
            if (!std::isfinite(constant_)) {
                fail(std::string("Non-finite value (") + (std::isnan(constant_) ? "nan" : "inf") + ")", text_, -1, where);
            }
            return;
        }
    } catch (const mu::ParserError& e) {
        rethrow(e, text_, where);
    }
    impl_ = std::move(impl);
}

ScalarExpression::ScalarExpression(const ScalarExpression& other)
    : text_(other.text_), constant_(other.constant_),
      impl_(other.impl_ ? std::make_unique<Impl>(other.text_, other.impl_->where) : nullptr)
{
}

ScalarExpression& ScalarExpression::operator=(const ScalarExpression& other)
{
    if (this != &other) *this = ScalarExpression(other);
    return *this;
}

ScalarExpression::ScalarExpression(ScalarExpression&&) noexcept = default;
ScalarExpression& ScalarExpression::operator=(ScalarExpression&&) noexcept = default;
ScalarExpression::~ScalarExpression() = default;

Real ScalarExpression::operator()(Real x, Real y, Real z) const
{
    if (!impl_) return constant_;
    impl_->x = x;
    impl_->y = y;
    impl_->z = z;
    const Real v = impl_->parser.Eval();
    if (!std::isfinite(v)) {
        throw Error("Formula \"" + text_ + "\" gives " + (std::isnan(v) ? "nan" : "inf") + " at (x y z) = "
                    + point(x, y, z) + " in " + impl_->where);
    }
    return v;
}

namespace detail {

std::vector<ScalarExpression> expressionComponents(const Dictionary& d, const std::string& key, int dim)
{
    if (dim < 1 || dim > 3) throw Error("A vector field has 1 to 3 components, not " + std::to_string(dim));
    const std::string each = "each a number or a formula in double quotes";
    const std::string expected = "a vector of " + std::to_string(dim) + " components (" + each + ")";
    const Value& v = singleValue(d.entry(key), d, expected.c_str());
    if (!v.isList()) wrongType(v, d, key, expected);
    if (v.items.size() != std::size_t(dim)) {
        const std::string path = d.path().empty() ? key : d.path() + "/" + key;
        throw Error("Wrong number of components in " + v.location.str() + ", entry '" + path + "'; expected "
                    + std::to_string(dim) + " (" + joined({variableNames.begin(), variableNames.begin() + dim})
                    + "), " + each + ", found " + std::to_string(v.items.size()) + ": " + v.str());
    }
    std::vector<ScalarExpression> out;
    out.reserve(v.items.size());
    for (int i = 0; i < dim; ++i) out.emplace_back(v.items[std::size_t(i)], d, key, i + 1);
    return out;
}

} // namespace detail

} // namespace sph
