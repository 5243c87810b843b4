#pragma once
// Basic numeric types. Double precision throughout; vectors are Eigen fixed-size columns so that
// 1D, 2D and 3D code is one template.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace sph {

using Real = double;
using Index = std::int64_t;

template <int Dim>
using Vec = Eigen::Matrix<Real, Dim, 1>;

template <int Dim>
using Mat = Eigen::Matrix<Real, Dim, Dim>;

} // namespace sph
