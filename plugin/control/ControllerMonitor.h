#pragma once
// Writes the per-sample record of a controller (its ControllerTask's ControlSample) as CSV, one
// row per sample, written whole and flushed (docs/outputs.md, "ControllerMonitor"):
//   sample,time,<row>.measured,<row>.desired (per effector row),error_norm,
//   <cable>.lambda,<cable>.delta_a (per actuator),saturated
// sample k, time t_k (s); <row>.measured = y_k, <row>.desired = y_d(t_k) (mm), rows named
// <effector>.<axis> (<effector>.<point>.<axis> when it has several points; axis x, y, z for the
// unit axes, d0 d1 d2 for other directions); error_norm = |y_k - y_d| (mm); lambda (mN) and
// delta_a (mm, shortening) the solver's values at sample k; saturated 1 when ControllerTask flagged
// the sample (a command clamped to a limit, or an actuator held at one at k), else 0. The count of
// saturated samples is in the controller's summary line at the end of the run.
#include "core/OutputWriter.h"
#include "control/Controller.h"

namespace soro {

class ControllerMonitor : public Component, public OutputWriter {
public:
    Link<Controller> controller{this, "controller", "Controller", "The controller written (default: the one of this node)"};
    Attr<std::string> filename{this, "filename", "control.csv", "", "Output file (CSV), relative to the run's output directory"};
    std::vector<OutputName> getOutputNames() const override { return {{filename.get(), &filename}}; }

    void init(Scene& scene) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
    const Controller& getController() const { return *controller_; }

private:
    const Controller* controller_ = nullptr;
};

}  // namespace soro
