#pragma once
// One run of a stability map (sphStability): a copy of the case with the run's settings as
// -set overrides, its applications as child processes (OMP_NUM_THREADS=1, a time limit), and
// the classification of how it ended.
#include <filesystem>
#include <string>
#include <vector>

namespace sph::stability {

struct RunSettings {
    std::string correction; // a correction model name
    std::string kernel;     // a kernel model name
    double cfl = 0.25;
    double disorder = 0.0;  // initial jitter, particle spacings
    double dx = 0.0;
    std::string label() const;
};

// How a run ended (issue: stability maps):
//   stable        reached endTime, total energy did not grow;
//   guardStop     a stability guard stopped it (density band, non-finite state, time step);
//   particleLoss  particles left the domain (the domain guard) or went through a wall (beyond
//                 the centres of the first wall layer at the end);
//   energyGrowth  reached endTime, but E(end) > (1 + energyGrowth) max E over the first quarter;
//   crash         any other failure: a signal, an unexpected error, the time limit.
struct RunResult {
    RunSettings settings;
    std::string outcome;
    std::string detail;     // which guard, the signal, ...
    double timeReached = 0; // the last time the solver logged
    double wallSeconds = 0;
    double accuracy = -1;   // the case's metric (-1: not available)
};

struct Driver {
    std::filesystem::path caseDir;  // the base case (system/, constant/)
    std::filesystem::path runsDir;  // postProcessing/sphStability/runs
    std::filesystem::path binDir;   // where generateParticles and the solver are
    std::string application;
    double endTime = 0;
    double energyGrowth = 0.05;
    double timeout = 600;
    std::string accuracy;           // surgeFront | dropletShape | none
    std::filesystem::path reference; // surgeFront: Martin & Moyce's table (T, Z)
    std::string correctionExtra;    // entries added to every matrix correction's dictionary
    std::vector<std::string> extraSets;
};

// A running child: its pid and when it started (waited for by the caller).
struct Child {
    int pid = -1;
    double started = 0;
};

// Prepares the run directory and runs generateParticles (blocking, it is quick), then starts the
// solver; returns the solver's child, or pid -1 with `failed` set when the preparation failed.
Child startRun(const Driver& d, const RunSettings& s, RunResult& failed);

// Classifies a finished solver run from its exit status and its log and output files.
RunResult finishRun(const Driver& d, const RunSettings& s, int status, bool timedOut, double seconds);

double now();

} // namespace sph::stability
