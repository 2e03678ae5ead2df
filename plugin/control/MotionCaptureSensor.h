#pragma once
// A motion-capture sensor on the simulated robot (the paper's OptiTrack): at every sample k it
// measures the plant's effector rows (the delta_e of the plant's ConstraintSolver at t_k, mm) and
// adds independent Gaussian noise N(0, sigma^2) to each row, from a std::mt19937_64 seeded with
// `seed` at the start of every run (so a run, and a rerun after reset, is deterministic for a
// seed). Linked from a controller as `sensor="@/Plant/mocap"`; see control/RobotInterface.h.
//
//   <MotionCaptureSensor name="mocap" sigma="0.1" seed="7"/>
#include "control/RobotInterface.h"

namespace soro {

class ConstraintSolver;

class MotionCaptureSensor : public EffectorSensor {
public:
    Link<ConstraintSolver> solver{this, "solver", "ConstraintSolver",
                                  "The plant's ConstraintSolver whose PositionEffectors are measured (default: the one of this node)"};
    Attr<double> sigma{this, "sigma", 0.1, "mm", "Standard deviation of the Gaussian noise on each measured row", Check().nonNegative()};
    Attr<int> seed{this, "seed", 1, "", "Seed of the noise generator (std::mt19937_64), reseeded at the start of every run"};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;

    int getRowCount() const override;
    std::unique_ptr<MeasurementSource> makeMeasurementSource(const RunContext& context) const override;
    const ConstraintSolver& getSolver() const { return *solver_; }

private:
    const ConstraintSolver* solver_ = nullptr;
};

}  // namespace soro
