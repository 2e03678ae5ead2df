#include "control/MotionCaptureSensor.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"

#include <cstdio>
#include <random>

namespace soro {

namespace {

// The per-run side: the generator (its state changes at every sample) and the plant's task.
class MotionCapture final : public MeasurementSource {
public:
    MotionCapture(const MotionCaptureSensor& component, const RunContext& context)
        : component_(component), context_(context), generator_(static_cast<std::uint64_t>(component.seed.get())),
          noise_(0.0, 1.0) {}

    std::string describe() const override {
        char text[64];
        std::snprintf(text, sizeof text, "sigma %.3g mm, seed %d", component_.sigma.get(), component_.seed.get());
        return component_.describe() + " on " + component_.getSolver().getPath() + " (" + text + ")";
    }

    EffectorMeasurement measure(const SampleInfo& sample, const ConstraintSpace&) override {
        if (!task_) task_ = &findConstraintSolverTask(component_, context_, component_.getSolver());
        // The plant's effector rows at t_k, plus one noise draw per row (none when sigma = 0).
        EffectorMeasurement m{sample.time, task_->getConstraintSpace().deltaE};
        if (component_.sigma.get() > 0)
            for (Eigen::Index i = 0; i < m.rows.size(); ++i) m.rows[i] += component_.sigma.get() * noise_(generator_);
        return m;
    }

private:
    const MotionCaptureSensor& component_;
    const RunContext& context_;
    const ConstraintSolverTask* task_ = nullptr;
    std::mt19937_64 generator_;
    std::normal_distribution<double> noise_;  // N(0, 1), scaled by sigma
};

}  // namespace

void MotionCaptureSensor::init(Scene&) { solver_ = &findConstraintSolver(*this, solver, solver.get()); }

void MotionCaptureSensor::addToSystem(SystemBuilder&) {
    if (solver_->getEffectors().empty()) fail(solver, solver_->describe() + " has no PositionEffector to measure");
}

int MotionCaptureSensor::getRowCount() const { return solver_->getEffectorRowCount(); }

std::unique_ptr<MeasurementSource> MotionCaptureSensor::makeMeasurementSource(const RunContext& context) const {
    return std::make_unique<MotionCapture>(*this, context);
}

}  // namespace soro
