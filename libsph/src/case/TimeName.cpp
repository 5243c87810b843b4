// Time directory names (OpenFOAM `general` format) and write times from the write index.
#include "sph/case/TimeName.hpp"

#include "sph/core/Error.hpp"

#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>

namespace sph {

std::string timeName(Real t, int precision)
{
    if (!std::isfinite(t)) {
        throw Error("Cannot name a time directory for the time " + std::to_string(t));
    }
    if (precision < 1 || precision > 17) {
        throw Error("Time precision " + std::to_string(precision) + " is outside 1..17");
    }
    if (t == 0) return "0"; // also -0, which would otherwise give a "-0" directory
    // The default float field of an ostream is printf's %g; the classic locale keeps the decimal
    // point a '.' whatever the user's LC_NUMERIC says.
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out << std::setprecision(precision) << t;
    return out.str();
}

Real writeTime(Real startTime, Real interval, std::int64_t index)
{
    return startTime + static_cast<Real>(index) * interval;
}

} // namespace sph
