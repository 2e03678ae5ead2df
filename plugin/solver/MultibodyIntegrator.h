#pragma once
// Settings of the Simbody integrator that advances rigid bodies between samples. A scene without
// one uses RungeKuttaMerson with accuracy 1e-6.
#include "core/Component.h"

namespace soro {

class MultibodyIntegrator : public Component {
public:
    Attr<std::string> method{this, "method", "RungeKuttaMerson", "",
                             "Simbody integrator: RungeKuttaMerson, RungeKuttaFeldberg, RungeKutta3, SemiExplicitEuler2 or Verlet",
                             Check().oneOf({"RungeKuttaMerson", "RungeKuttaFeldberg", "RungeKutta3", "SemiExplicitEuler2", "Verlet"})};
    Attr<double> accuracy{this, "accuracy", 1e-6, "", "Relative accuracy of the error-controlled integrator",
                          Check().positive().below(1.0)};
    Attr<double> maxStepSize{this, "maxStepSize", 0.0, "s", "Largest internal step (0: no limit)", Check().nonNegative()};
    void init(Scene& scene) override;
};

}  // namespace soro
