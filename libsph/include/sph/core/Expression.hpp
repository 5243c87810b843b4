#pragma once
// Fields of position given in a dictionary as numbers or as formulas of x, y and z:
//
//     pressure  "0.25*1000*(cos(4*pi*x) + cos(4*pi*y))";
//     velocity  ("sin(2*pi*x)*cos(2*pi*y)" "-cos(2*pi*x)*sin(2*pi*y)");
//     velocity  (1 0);                       // plain numbers stay valid
//     velocity  ("x < 0.5 ? 1 : 0" 0);       // numbers and formulas can be mixed
//
// Each value (each component of a vector) is a number or a formula in double quotes. Formulas
// are read by muparser 2.3:
//   variables   x y z (a coordinate the problem does not have, z in 2D, is 0)
//   constants   pi e
//   operators   + - * / ^ (power), < > <= >= == !=, && ||, c ? a : b
//   functions   sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh exp
//               ln log (both natural) log2 log10 sqrt abs sign rint min max sum avg
// No space may stand between a function's name and its '('. A number keeps exactly the double
// that Dictionary::get<Real> gives for it. An error (an unknown name, a syntax error, a wrong
// number of components) names the file, the line, the entry and the character of the formula.
//
// Evaluating is not thread-safe (the parser keeps its own stack and variables): evaluate from
// one thread, or give each thread its own copy; copies are independent.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sph {

// A scalar field of position: a number or a formula in x, y, z.
class SPH_EXPORT ScalarExpression {
public:
    // Reads entry `key` of d, which must have one item, a number or a string.
    ScalarExpression(const Dictionary& d, const std::string& key);
    // One item of entry `key` of d (e.g. a component of a vector); component (1-based, 0 for
    // none) is named in errors.
    ScalarExpression(const Value& item, const Dictionary& d, const std::string& key, int component = 0);

    ScalarExpression(const ScalarExpression& other);
    ScalarExpression& operator=(const ScalarExpression& other);
    ScalarExpression(ScalarExpression&&) noexcept;
    ScalarExpression& operator=(ScalarExpression&&) noexcept;
    ~ScalarExpression();

    // Throws sph::Error naming the entry and the point if the formula gives inf or nan there.
    Real operator()(Real x, Real y = 0, Real z = 0) const;
    template <int Dim>
    Real operator()(const Vec<Dim>& p) const
    {
        static_assert(Dim >= 1 && Dim <= 3, "positions have 1 to 3 coordinates");
        if constexpr (Dim == 1) return (*this)(p[0]);
        else if constexpr (Dim == 2) return (*this)(p[0], p[1]);
        else return (*this)(p[0], p[1], p[2]);
    }

    // True for a number and for a formula that uses none of x, y, z: the same value everywhere.
    bool isConstant() const { return !impl_; }
    // The item as written: the number's token or the formula.
    const std::string& text() const { return text_; }

private:
    struct Impl; // the muparser parser and the variables it is bound to
    std::string text_;
    Real constant_ = 0;          // the value when isConstant()
    std::unique_ptr<Impl> impl_; // null when isConstant()
};

namespace detail {
// The Dim items of the list entry `key (a b c)` of d; an error names the expected count.
SPH_EXPORT std::vector<ScalarExpression> expressionComponents(const Dictionary& d, const std::string& key,
                                                              int dim);
} // namespace detail

// A vector field of position: `key (a b c)` with Dim items, each a number or a formula.
// Header-only over ScalarExpression, so it needs no export and works for every Dim.
template <int Dim>
class VectorExpression {
    static_assert(Dim >= 1 && Dim <= 3, "positions have 1 to 3 coordinates");

public:
    VectorExpression(const Dictionary& d, const std::string& key)
        : components_(detail::expressionComponents(d, key, Dim))
    {
    }

    Vec<Dim> operator()(const Vec<Dim>& p) const
    {
        Vec<Dim> v;
        for (int i = 0; i < Dim; ++i) v[i] = components_[std::size_t(i)](p);
        return v;
    }

    bool isConstant() const
    {
        for (const auto& c : components_) {
            if (!c.isConstant()) return false;
        }
        return true;
    }

    const ScalarExpression& component(int i) const { return components_.at(std::size_t(i)); }

private:
    std::vector<ScalarExpression> components_;
};

} // namespace sph
