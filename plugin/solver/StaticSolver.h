#pragma once
// Quasi-static soft body (Eq. 1-3 of the seed paper): at every sample, Newton's method on
// f_ext + f_int(x) = 0 from the previous equilibrium, with a backtracking line search (on the total
// potential, or a natural monotonicity test for force fields without one), tolerances on the residual and
// on the correction, and an adaptive load continuation from the load that holds the previous
// equilibrium to the sample's load (fem/StaticNewton.h, docs/solvers.md). Not converging within
// the budget of load pieces is a runtime error naming the sample, how far the load got, the pieces
// and the residual history; the last converged state is kept.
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
    Attr<bool> lineSearch{this, "lineSearch", true, "",
                          "Backtracking line search on the total potential energy (without a potential: on the simplified Newton correction, Deuflhard's natural monotonicity test)"};
    Attr<int> loadSteps{this, "loadSteps", 1, "",
                        "The first load piece of a sample is 1/loadSteps of the way from the load that holds the previous equilibrium "
                        "to the sample's load; a piece that fails is retried at half the size, the piece after a success is twice as large",
                        Check().atLeast(1)};
    Attr<int> maxLoadPieces{this, "maxLoadPieces", 256, "", "Load pieces tried per sample (converged or not) before Newton gives up",
                            Check().atLeast(1)};
    Attr<double> minLoadPiece{this, "minLoadPiece", 1e-6, "",
                              "Smallest load piece, as a fraction of the way from the previous equilibrium's load to the sample's load",
                              Check().positive().below(1)};

    std::unique_ptr<SoftBodyStepper> makeStepper(double dt) const override;
};

}  // namespace soro
