// Run and write control (see TimeControl.hpp).
#include "sph/case/TimeControl.hpp"

#include "sph/case/TimeName.hpp"
#include "sph/core/Error.hpp"

#include <cmath>

namespace sph {

TimeControl::TimeControl(Case& c)
{
    const Dictionary& d = c.controlDict();
    latest_ = d.getChoice("startFrom", {"startTime", "latestTime"}, "startTime") == "latestTime";
    startTime_ = d.getOrDefault<Real>("startTime", 0.0);
    endTime_ = d.get<Real>("endTime");
    writeInterval_ = d.get<Real>("writeInterval");
    precision_ = d.getOrDefault<int>("timePrecision", 6);
    if (!(endTime_ > startTime_)) d.error("endTime", "endTime must be larger than startTime");
    if (!(writeInterval_ > 0)) d.error("writeInterval", "writeInterval must be positive");
    if (precision_ < 1 || precision_ > 17) d.error("timePrecision", "timePrecision must be in 1..17");
    // Two output times must not share a directory name.
    const Index last = writeIndex(endTime_);
    if (sph::timeName(writeTimeOf(last), precision_) == sph::timeName(writeTimeOf(last - 1), precision_)) {
        d.error("timePrecision", "timePrecision " + std::to_string(precision_)
                                     + " is too small: consecutive output times get the same name");
    }
}

std::string TimeControl::startDirectory(Case& c, const std::string& setFile) const
{
    return startDirectory(c, std::vector<std::string>{setFile});
}

std::string TimeControl::startDirectory(Case& c, const std::vector<std::string>& setFiles) const
{
    auto holds = [&](const std::string& dir) {
        for (const std::string& f : setFiles) {
            if (c.has(dir + "/" + f)) return true;
        }
        return false;
    };
    std::string names;
    for (const std::string& f : setFiles) names += (names.empty() ? "" : " or ") + f;
    if (!latest_) {
        const std::string name = sph::timeName(startTime_, precision_);
        if (!holds(name)) {
            throw Error("No initial state " + name + "/" + setFiles.front() + " in " + c.root().string()
                        + " (startFrom startTime; startTime " + name
                        + "): run generateParticles first");
        }
        return name;
    }
    std::string latest;
    for (const std::string& t : c.timeDirectories()) {
        if (holds(t)) latest = t;
    }
    if (latest.empty()) {
        throw Error("startFrom latestTime: no time directory of " + c.root().string() + " holds " + names
                    + " (system/controlDict)");
    }
    return latest;
}

Index TimeControl::writeIndex(Real t) const
{
    return Index(std::floor((t - startTime_) / writeInterval_ + 1e-9));
}

Real TimeControl::writeTimeOf(Index k) const { return writeTime(startTime_, writeInterval_, k); }

std::string TimeControl::timeName(Real t) const { return sph::timeName(t, precision_); }

Real TimeControl::clip(Real t, Real dt, Real& target, bool& landed) const
{
    Real next = writeTimeOf(writeIndex(t) + 1);
    if (next > endTime_) next = endTime_;
    landed = false;
    // Land on the output time if this step reaches it (or would stop just short of it).
    if (t + dt >= next - 1e-9 * writeInterval_) {
        dt = next - t;
        landed = true;
    } else if (t + 1.5 * dt > next) {
        dt = 0.5 * (next - t); // two even steps rather than a tiny last one
    }
    target = next;
    return dt;
}

} // namespace sph
