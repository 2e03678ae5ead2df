#pragma once
// Static equilibrium of a soft body by Newton's method (numerics layer, StaticSolver in scenes).
//
// Solves r(x) = f_ext + f_int(x) = 0 on the free DOFs (SoftBodyModel.h) by a globalized Newton
// method (fem/Continuation.h):
//   K(x_i) dx = r(x_i),  x_{i+1} = x_i + a dx,
// with a backtracking line search on the total potential Pi = W - f_ext.x where the model has one
// (SoftBodyModel::hasPotential), else Deuflhard's natural monotonicity test on the simplified Newton
// correction (SOFA's corotational "large" force is not the gradient of an energy). A trial where an element is undefined (an inverted NeoHookean element:
// W = +inf) is backed off. Converged when ||r||_2 <= residualTolerance * max(||f||_2, ||f_0||_2, 1 mN)
// (f the load of the piece, f_0 the one of the piece's start state), or when a full Newton step is
// below correctionTolerance (||dx||_inf, mm: the residual is then at round-off level), or when the
// residual is within 1e3 times the tolerance and an iteration no longer halves it (the round-off
// floor of large meshes).
//
// Load continuation. The load goes from f_start = -f_int(x_start) (free DOFs), the load that holds
// the start state in equilibrium (zero at rest), to f_ext along f(t) = f_start + t (f_ext - f_start):
// a start state already in equilibrium under f_ext converges at iteration 0, and a sample that
// repeats the loads of the last one does not re-ramp from zero. The pieces of t are adaptive
// (AdaptiveContinuation): the first is 1/loadSteps; a piece whose Newton fails (not converged in
// maxIterations, no line-search step, a non-finite residual, an undefined element, a tangent with
// no positive definite approximation) is retried from the last converged state at half the size,
// the piece after a success is twice as large; NewtonError when maxLoadPieces pieces were tried or
// a piece would be smaller than minLoadPiece (the message says how far t got, the pieces and the
// last piece's residual history).
//
// Where the exact tangent is not positive definite, the iteration uses the force fields' positive
// approximation (addPositiveStiffness: SOFA's R K0 R^T for corotational elements) and converges
// more slowly; getPositiveTangentFactorizations() counts those. A tangent that is still not
// positive definite at a converged state (the start of a piece) is a NewtonError at once.
//
// The solver object is a workspace: it keeps the sparse pattern, the CHOLMOD analysis and the
// last factor of K, which the constraint solver reuses for compliance solves (Eq. 4-5), and the
// last equilibrium it converged to with its load: solving that again (same x, same f_ext, bit for
// bit) is converged at iteration 0 even where the criterion that accepted it was the correction
// or the round-off floor, not ||r|| <= tolerance.
#include "fem/CholmodSolver.h"
#include "fem/SoftBodyModel.h"

#include <functional>
#include <stdexcept>

namespace soro::fem {

struct NewtonSettings {
    int maxIterations = 25;
    double residualTolerance = 1e-10;  // relative (see above)
    double correctionTolerance = 1e-9; // mm
    bool lineSearch = true;
    int loadSteps = 1;           // the first load piece is 1/loadSteps of the way
    int maxLoadPieces = 256;     // budget of load pieces tried per solve, converged or not
    double minLoadPiece = 1e-6;  // the smallest load piece (fraction of the way)
};

struct NewtonReport {
    int iterations = 0;                  // over all load pieces, converged or not
    std::vector<double> residualHistory; // ||r||_2 before each iteration, then at the end (mN), all pieces
    int pieces = 0;                      // load pieces that converged (0: the start was in equilibrium)
    int rejectedPieces = 0;              // load pieces retried at half the size
    double loadFraction = 0;             // t reached (1 when solved)
};

// Newton did not converge (or the tangent is not positive definite): x is left unchanged.
class NewtonError : public std::runtime_error {
public:
    NewtonError(const std::string& what, NewtonReport report) : std::runtime_error(what), report_(std::move(report)) {}
    const NewtonReport& getReport() const { return report_; }

private:
    NewtonReport report_;
};

class StaticNewton {
public:
    StaticNewton(const SoftBodyModel& model, NewtonSettings settings);
    // x: start and result (3n). Throws NewtonError, leaving x as it was.
    NewtonReport solve(Eigen::VectorXd& x, const Eigen::VectorXd& externalForce);
    // Factor K(x) (for compliance solves at a given configuration). Throws NewtonError if K is not
    // positive definite.
    void factorAt(const Eigen::VectorXd& x);
    // The same with further terms added to K before the factorization (addExtra(K): the constraint
    // solver's pressure stiffness, in the pattern's couplings). Returns false when K with them was
    // not positive definite and the factor is of K alone (or of its fallbacks, as factorAt).
    bool factorAt(const Eigen::VectorXd& x, const std::function<void(SparseAssembler&)>& addExtra);
    // The factor of the last K assembled (by solve or factorAt).
    CholmodSolver& updFactor() { return solver_; }
    SparseAssembler& updMatrix() { return K_; }
    // Factorizations that fell back to the positive tangent approximation (the exact one was indefinite).
    int getPositiveTangentFactorizations() const { return positiveTangentFactorizations_; }
    const SoftBodyModel& getModel() const { return model_; }
    // The model changed (a stiffness scale): the last equilibrium is no longer one.
    void forgetLastSolution() { lastSolution_.resize(0); }

private:
    class System;
    void factor(const Eigen::VectorXd& x, int iteration, const NewtonReport& report);

    const SoftBodyModel& model_;
    NewtonSettings settings_;
    SparseAssembler K_;
    CholmodSolver solver_;
    int positiveTangentFactorizations_ = 0;
    Eigen::VectorXd lastSolution_, lastLoad_;  // the last equilibrium converged to, and its f_ext (free DOFs)
    double lastResidual_ = 0;                  // ||r|| there (mN)
};

// "||r|| = 1.2e-3 mN" style list of a residual history, for messages.
std::string formatResidualHistory(const std::vector<double>& history);

}  // namespace soro::fem
