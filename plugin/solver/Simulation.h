#pragma once
// A run of a Scene: the State that changes, the Simbody integrator between samples, and the
// SampleTasks of the components, called at every sample t_k = k dt (PeriodicEventHandler).
//
//   Simulation sim(*scene);
//   RunOptions options; options.samples = 100; options.outputDirectory = "out";
//   sim.run(options);
//   sim.reset();  // back to the scene's initial State; a new run gives identical results
//
// One Simulation at a time per Scene (the scene's sample event calls back into it); use one Scene
// per thread to run variants in parallel.
//
// A failure in a sample (a solver not converging, a non-finite or inverted soft-body state, a
// singular W_aa, a controller's non-finite command, ...: docs/errors.md, "Numerical failures")
// stops the run at that sample: the State goes back to the one of the last completed sample
// (its variables are copied after every sample: SystemBuilder::copyVariables), every task writes it as its last good state (SampleTask::
// writeLastGoodState; when none does, writeFallbackLastGoodState writes the soft bodies and rigid
// bodies, io/LastGoodState.h), the tasks finish (outputs closed) and run() throws a RuntimeError
//   "sample K (t = T s): <component>: <what went wrong>; last good state (sample K-1, t = T' s)
//    written to <files>".
#include "core/Sample.h"
#include "core/Scene.h"

#include <atomic>
#include <functional>
#include <optional>
#include <stdexcept>

namespace soro {

// A failure while running (exit code 1 in the soro command); names the sample and time.
class RuntimeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Simulation;

struct RunOptions {
    std::optional<double> duration;  // s; or
    std::optional<long> samples;     // number of samples after the current one
    std::string outputDirectory = ".";
    std::function<void(const SampleInfo& sample, long lastSample)> progress;  // after each sample
    const std::atomic<bool>* stopRequested = nullptr;  // checked at every sample (SIGINT/SIGTERM)
    // Called once the run's tasks exist, before its first sample: a program sets run-time commands
    // or goals on them (findTask), e.g. a design sweep driving the cables itself.
    std::function<void(Simulation& simulation)> onStart;
    bool quiet = false;  // RunContext::quiet: no end-of-run summary lines from the tasks
    // On a failure, write the last good state (SampleTask::writeLastGoodState, or the fallback
    // files) into outputDirectory; false: only close the outputs (e.g. a sweep's scratch runs).
    bool writeLastGoodState = true;
};

struct RunSummary {
    long samples = 0;           // samples taken in this run (not counting the initial one)
    double simulatedTime = 0;   // s
    double wallSeconds = 0;
    bool stopped = false;       // stopped by stopRequested
};

class Simulation {
public:
    explicit Simulation(Scene& scene);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    // Runs from the current State; throws RuntimeError (last good state written, outputs closed
    // first; the State is then that of the last completed sample).
    RunSummary run(const RunOptions& options);
    // Back to the scene's initial State (time 0).
    void reset();
    const SimTK::State& getState() const { return state_; }
    // The task a component made for the current (or last finished) run; nullptr if none.
    SampleTask* findTask(const Component& component) const;
    // Continue from a State copied earlier from this simulation (or from the scene).
    void setState(const SimTK::State& state);

private:
    void sample(SimTK::State& state, long index);
    // After a failure: the last good state written by the tasks (or the fallback); the text for
    // the error message ("last good state (sample K, t = T s) written to ...").
    std::string writeLastGoodState(const RunOptions& options);

    Scene& scene_;
    SimTK::State state_;
    SimTK::State lastGood_;  // the State of lastSample_ after its tasks (the last completed sample)
    std::vector<std::unique_ptr<SampleTask>> tasks_;  // of the current run, in phase order
    std::vector<std::pair<const Component*, SampleTask*>> taskOwners_;
    long lastSample_ = -1;
    const RunOptions* options_ = nullptr;
    long finalSample_ = 0;
    std::unique_ptr<RunContext> context_;  // of the current run
};

}  // namespace soro
