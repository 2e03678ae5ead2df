#pragma once
// Writes the constraint space of a ConstraintSolver as JSON Lines (docs/constraints.md): one JSON
// object per written sample, on one line, written whole and flushed, with the fields
//   sample, time (s),
//   effectors   name -> measured position [x,y,z] (mm) of its point, or a list of them when it has several,
//   actuators   name -> {"delta": delta_a (mm, shortening), "lambda": tension (mN, a force),
//                        "length": L (mm), "saturated": held at a force or displacement limit},
//   W_ea (e x m), W_aa (m x m) (mm/mN), J = W_ea W_aa^+ (e x m, mm/mm; Eq. 12), as arrays of rows
//   (rows: effector rows x, y, z of each point in scene order; columns: actuators in scene order),
//   singular_values_W_ea (min(e, m) values, decreasing, mm/mN).
// Names are the components' names, or their paths when a name occurs twice among the solver's
// actuators or effectors. Numbers are written by nlohmann::json in their shortest round-trip form
// (they read back exactly); non-finite numbers are written as null.
#include "core/OutputWriter.h"
#include "constraint/JacobianAnalysis.h"

namespace soro {

class ConstraintMonitor : public Component, public OutputWriter {
public:
    Link<ConstraintSolver> solver{this, "solver", "ConstraintSolver", "The ConstraintSolver written (default: the one of this node)"};
    Attr<std::string> filename{this, "filename", "constraints.jsonl", "", "Output file (JSON Lines), relative to the run's output directory"};
    std::vector<OutputName> getOutputNames() const override { return {{filename.get(), &filename}}; }
    Attr<int> every{this, "every", 1, "samples", "Write every N samples (the initial state is always written)", Check().atLeast(1)};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
    const ConstraintSolver& getSolver() const { return *solver_; }

private:
    const ConstraintSolver* solver_ = nullptr;
};

}  // namespace soro
