#pragma once
// Names of time directories, as OpenFOAM's `general` time format: the shortest of fixed and
// scientific notation with `precision` significant digits (printf "%.6g"), so 0.1*3 is "0.3",
// not "0.30000000000000004". Output times come from the write index, never from a running sum,
// so that the thousandth write lands on the same time as the first times one thousand.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <cstdint>
#include <string>

namespace sph {

// "0", "0.1", "1e-05", "2"; independent of the C locale. Throws sph::Error for a non-finite time
// or a precision outside 1..17. Negative zero is named "0".
SPH_EXPORT std::string timeName(Real t, int precision = 6);

// Time of the index-th write: startTime + index*interval, evaluated as one product.
SPH_EXPORT Real writeTime(Real startTime, Real interval, std::int64_t index);

} // namespace sph
