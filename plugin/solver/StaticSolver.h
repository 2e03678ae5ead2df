#pragma once
// Quasi-static soft body (Eq. 1-3 of the seed paper): at every sample, Newton's method on
// f_ext + f_int(x) = 0 from the previous equilibrium, with a backtracking line search, tolerances
// on the residual and on the correction, and optional load stepping (fem/StaticNewton.h). Not
// converging is a runtime error naming the sample, the iterations and the residual history; the
// last converged state is kept.
#include "solver/SoftBodySolver.h"

namespace soro {

class StaticSolver : public SoftBodySolver {
public:
    Attr<int> newton_iterations{this, "newton_iterations", 25, "", "Maximum Newton iterations per load step", Check().atLeast(1)};
    Attr<double> relative_residual_tolerance_threshold{
        this, "relative_residual_tolerance_threshold", 1e-10, "",
        "Converged when ||r|| <= this * max(||f_ext||, ||f_int(x0)||, 1 mN)", Check().positive()};
    Attr<double> absolute_correction_tolerance_threshold{this, "absolute_correction_tolerance_threshold", 1e-9, "mm",
                                                         "Converged when a full Newton step moves no node more than this", Check().nonNegative()};
    Attr<bool> lineSearch{this, "lineSearch", true, "", "Backtracking line search on the total potential energy"};
    Attr<int> loadSteps{this, "loadSteps", 1, "", "Apply the loads in this many equal increments at each sample", Check().atLeast(1)};

    std::unique_ptr<SoftBodyStepper> makeStepper(double dt) const override;
};

}  // namespace soro
