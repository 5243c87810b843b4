#pragma once
// Run and write control from system/controlDict (OpenFOAM's keywords):
//   startFrom      startTime | latestTime   (default startTime)
//   startTime      0;                       time of the initial state (its time directory)
//   endTime        2.0;                     required
//   writeInterval  0.02;                    required: output every writeInterval of simulated time
//   timePrecision  6;                       significant digits of time directory names
// Output times are startTime + k writeInterval computed from the index k (never a running sum);
// the time step is shortened to land on them exactly.
#include "sph/case/Case.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <string>
#include <vector>

namespace sph {

class SPH_EXPORT TimeControl {
public:
    explicit TimeControl(Case& c);

    Real startTime() const { return startTime_; }  // of the original run (write index 0)
    Real endTime() const { return endTime_; }
    Real writeInterval() const { return writeInterval_; }
    int precision() const { return precision_; }
    bool restartRequested() const { return latest_; }

    // The time directory to start from: startTime's, or the latest one holding `setFile`
    // (e.g. "fluid.vtp") when startFrom is latestTime. Throws if there is none.
    std::string startDirectory(Case& c, const std::string& setFile) const;
    // The same for a set written as any of `setFiles` (fluid.vtp, or a parallel run's
    // fluid.pvtp).
    std::string startDirectory(Case& c, const std::vector<std::string>& setFiles) const;

    // Write index of time t (the largest k with writeTime(k) <= t, within rounding).
    Index writeIndex(Real t) const;
    Real writeTimeOf(Index k) const;
    std::string timeName(Real t) const;

    // The step to take from t: dt, shortened to land on the next write or the end time.
    // `landed` is set when t + dt is that output time (so the caller can snap t to it).
    Real clip(Real t, Real dt, Real& target, bool& landed) const;

private:
    Real startTime_;
    Real endTime_;
    Real writeInterval_;
    int precision_;
    bool latest_;
};

} // namespace sph
