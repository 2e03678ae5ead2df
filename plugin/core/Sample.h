#pragma once
// The per-run side of components. A run (solver/Simulation) asks every component for a
// SampleTask; tasks hold what changes during a run and is not in the Simbody State (solver
// workspaces, open output files). At every sample time t_k = k * dt the tasks are called in
// phase order: soft-body solvers, then mappings (mapped points follow their bodies, so that
// controllers and outputs always see them where the body put them), then controllers, then outputs.
#include <functional>
#include <string>
#include <vector>

namespace SimTK {
class State;
}

namespace soro {

class Component;
class SampleTask;
class Scene;
class SystemBuilder;

struct RunContext {
    const Scene& scene;
    std::string outputDirectory;  // relative output file names are relative to this
    // The task another component made for this run (nullptr if none). Valid during atSample and
    // finish (tasks are all created before the first sample), e.g. for a controller to reach the
    // ConstraintSolver's task.
    std::function<SampleTask*(const Component&)> findTask;
    // No end-of-run summary lines on stderr (runs made by a program, e.g. a sweep's variants).
    bool quiet = false;
};

struct SampleInfo {
    long index = 0;     // k, 0 for the initial state
    double time = 0.0;  // t_k in s
};

class SampleTask {
public:
    enum class Phase { Solve = 0, Map = 1, Control = 2, Output = 3 };
    virtual ~SampleTask() = default;
    virtual Phase getPhase() const = 0;
    // Called at every sample with the State at t_k (realized to Stage::Velocity); may change it.
    virtual void atSample(const SampleInfo& sample, SimTK::State& state) = 0;
    // Called once when the run ends, normally or not: flush and close outputs. After a failure,
    // `lastSample` and `state` are those of the last completed sample.
    virtual void finish(const SampleInfo& /*lastSample*/, const SimTK::State& /*state*/) {}
    // Called when a run fails, before finish(): writes `state`, the State of the last completed
    // sample `sample`, in this output's own format, to files named as that output's last good
    // state (docs/outputs.md, "When a run fails"), and returns their paths. Tasks that write no
    // states return none (the default).
    virtual std::vector<std::string> writeLastGoodState(const SampleInfo& /*sample*/, const SimTK::State& /*state*/) {
        return {};
    }
};

}  // namespace soro
