#pragma once
// A run of a Scene: the State that changes, the Simbody integrator between samples, and the
// SampleTasks of the components, called at every sample t_k = k dt (PeriodicEventHandler).
//
//   Simulation sim(*scene);
//   RunOptions options; options.samples = 100; options.outputDirectory = "out";
//   sim.run(options);
//   sim.reset();  // back to the scene's initial State; a new run gives identical results
//
// A run can also be taken in parts (a program stepping it, e.g. the Python module's step()):
//   sim.begin(options);          // tasks made, outputs opened, the initial sample taken
//   sim.advanceTo(sim.getLastSample() + 1);  // ... as often as wanted
//   sim.end();                   // outputs closed
// and gives the same samples and the same output files as run() over the same samples.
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
#include <chrono>
#include <functional>
#include <memory>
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
    // Tasks of the run that belong to no component (e.g. the viewer's recorder, view/Recorder.h),
    // made after the components' tasks and run with them in phase order.
    std::function<std::vector<std::unique_ptr<SampleTask>>(const RunContext& context)> extraTasks;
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
    // The same run in parts. begin() makes the tasks, calls onStart and takes the current sample
    // (options.duration and options.samples are ignored); advanceTo(k) takes the samples up to k
    // (> getLastSample()); end() finishes the tasks. A failure in begin() or advanceTo() ends the
    // run as in run() and throws the same RuntimeError.
    void begin(const RunOptions& options);
    void advanceTo(long sample);
    RunSummary end();
    bool isRunning() const { return running_; }
    // The index of the last completed sample (-1 before the first of a new simulation).
    long getLastSample() const { return lastSample_; }
    // Back to the scene's initial State (time 0); a run in progress is ended first.
    void reset();
    const SimTK::State& getState() const { return *state_; }
    // The current State, kept alive and unchanged for as long as the reader holds it (a numpy
    // view from Python): while it is shared, the next sample goes into a new State.
    std::shared_ptr<const SimTK::State> shareState() const { return state_; }
    // The task a component made for the current (or last finished) run; nullptr if none.
    SampleTask* findTask(const Component& component) const;
    // Continue from a State copied earlier from this simulation (or from the scene); a run in
    // progress continues from it.
    void setState(const SimTK::State& state);

private:
    void sample(SimTK::State& state, long index);
    // After a failure: the last good state written by the tasks (or the fallback); the text for
    // the error message ("last good state (sample K, t = T s) written to ...").
    std::string writeLastGoodState(const RunOptions& options);
    // A failure during a run: back to the last completed sample, its state written, the tasks
    // finished; throws the RuntimeError naming the failing sample.
    [[noreturn]] void fail(const std::exception& e);

    Scene& scene_;
    std::shared_ptr<SimTK::State> state_;  // the current State, copy on write (shareState; core/CopyOnWrite.h)
    SimTK::State lastGood_;  // the State of lastSample_ after its tasks (the last completed sample)
    std::vector<std::unique_ptr<SampleTask>> tasks_;  // of the current run, in phase order
    std::vector<std::pair<const Component*, SampleTask*>> taskOwners_;
    long lastSample_ = -1;
    RunOptions options_;  // of the current run
    bool running_ = false;
    long firstSample_ = 0;  // the sample the current run began at
    long finalSample_ = 0;  // the last sample the current advanceTo takes
    std::chrono::steady_clock::time_point startTime_;
    std::unique_ptr<RunContext> context_;  // of the current run
    std::unique_ptr<SimTK::Integrator> integrator_;  // of the current run, from sample to sample
    std::unique_ptr<SimTK::TimeStepper> stepper_;
};

}  // namespace soro
