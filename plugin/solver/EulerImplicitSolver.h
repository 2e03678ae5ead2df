#pragma once
// Dynamic soft body: backward Euler with Rayleigh damping D = rayleighMass M + rayleighStiffness K
// (fem/ImplicitEuler.h), `substeps` steps of dt/substeps per sample, each with up to newtonIterations
// Newton iterations (1: the linearized implicit Euler of SOFA's EulerImplicitSolver; more: Newton
// with a line search, stopping when converged). A system matrix that is not positive definite is
// replaced by the one of the force fields' positive tangent. dampingStiffness="positive" puts that
// positive tangent into the damping (D = rayleighMass M + rayleighStiffness K+).
#include "solver/SoftBodySolver.h"

namespace soro {

class EulerImplicitSolver : public SoftBodySolver {
public:
    Attr<double> rayleighMass{this, "rayleighMass", 0.0, "1/s", "Rayleigh damping coefficient on the mass", Check().nonNegative()};
    Attr<double> rayleighStiffness{this, "rayleighStiffness", 0.0, "s", "Rayleigh damping coefficient on the stiffness", Check().nonNegative()};
    Attr<std::string> dampingStiffness{this, "dampingStiffness", "tangent", "",
                                       "The stiffness of the Rayleigh damping: tangent (K(x) at the start of the step, SOFA's) or "
                                       "positive (the force fields' positive tangent K+(x), R K0 R^T for the corotational ones). "
                                       "With formulation=\"energy\" the tangent is indefinite under compression, where "
                                       "rayleighStiffness K puts energy in (docs/solvers.md, \"Damping on the exact tangent\")",
                                       Check().oneOf({"tangent", "positive"})};
    Attr<int> newtonIterations{this, "newtonIterations", 1, "", "Newton iterations per time step (1: the linearized step of SOFA's EulerImplicitSolver; more: Newton with a line search, stopping when converged)", Check().atLeast(1)};
    Attr<int> substeps{this, "substeps", 1, "", "Time steps per sample (h = dt / substeps)", Check().atLeast(1)};

    void init(Scene& scene) override;
    std::unique_ptr<SoftBodyStepper> makeStepper(double dt) const override;
};

}  // namespace soro
