#pragma once
// Test fields of consistencyTest with their exact gradients (one sub-dictionary of `functions` in
// system/consistencyDict). Every function is defined in 3D; a distribution of dimension D lives in
// the subspace x_d = 0 for d >= D, so the same function serves 1D, 2D and 3D sets and its
// gradient there is the first D components. Vectors are given with 1 to 3 numbers, the missing
// ones zero (`(1)` is (1 0 0)).
//
//   piecewiseConstant  leftValue (default 1), rightValue (default 2): the paper's C0 field
//   piecewiseLinear    leftValue (0), leftGradient (1), rightValue (0), rightGradient (2):
//                      f = value + gradient . x on each side, the paper's C1 field (x then 2x)
//   polynomial         terms ((c px py pz) ...): f = sum c x^px y^py z^pz, exponents integers >= 0,
//                      trailing ones optional
//   sin                amplitude (1), wavenumber (k1 [k2 [k3]]), phase (same length, default 0):
//                      f = amplitude prod_d sin(2 pi (k_d x_d + phase_d)) over the axes given, the
//                      phase in periods (phase 0.25 turns sin into cos)
//
// The piecewise functions jump across the case's discontinuity (a plane through `point` with
// normal `normal`): "left" is behind the plane, "right" in front of it or on it.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Types.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sph::consistency {

using Vec3 = Vec<3>;

// Up to three numbers, padded with zeros.
Vec3 readVec3(const Dictionary& dict, const std::string& key);
Vec3 readVec3(const Dictionary& dict, const std::string& key, const Vec3& deflt);

struct Plane {
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::UnitX();
    bool inFront(const Vec3& x) const { return normal.dot(x - point) >= 0.0; }
};

class TestFunction {
public:
    virtual ~TestFunction() = default;
    virtual Real value(const Vec3& x) const = 0;
    virtual Vec3 gradient(const Vec3& x) const = 0;

    static const std::vector<std::string>& types();
    // Builds the function of `dict` (checking its keys); `jump` is required by the piecewise ones.
    static std::unique_ptr<TestFunction> New(const Dictionary& dict, const std::optional<Plane>& jump);
};

} // namespace sph::consistency
