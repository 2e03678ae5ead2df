#pragma once
// Static equilibrium of a soft body by Newton's method (numerics layer, StaticSolver in scenes).
//
// Solves r(x) = f_ext + f_int(x) = 0 on the free DOFs (SoftBodyModel.h):
//   K(x_i) dx = r(x_i),  x_{i+1} = x_i + alpha dx
// with a backtracking line search on the total potential Pi = W - f_ext.x (Armijo, halving alpha
// until Pi(x + alpha dx) <= Pi(x) - 1e-4 alpha r.dx, at most 10 times; an element made undefined
// by a trial step gives Pi = +inf and is backed off). Where the forces have no potential
// (SoftBodyModel::hasPotential() false: the Sofa formulation of corotational "large") Pi is no
// merit function and every step is taken in full, as SOFA does (a merit function for that case is
// future work). Converged when ||r||_2 <= residualTolerance *
// max(||f_ext||_2, ||f_int(x_0)||_2, 1 mN) or when a full Newton step is below correctionTolerance
// (||dx||_inf, mm: the residual is then at round-off level), or when the residual is within 1e3
// times the tolerance and an iteration no longer halves it (the round-off floor of large meshes). With loadSteps = S the load is applied as f_ext * s/S, s = 1..S.
//
// Where the exact tangent is not positive definite, the iteration uses the force fields' positive
// approximation (addPositiveStiffness: SOFA's R K0 R^T for corotational elements) and converges
// more slowly; getPositiveTangentFactorizations() counts those.
//
// The solver object is a workspace: it keeps the sparse pattern, the CHOLMOD analysis and the
// last factor of K, which the constraint solver reuses for compliance solves (Eq. 4-5).
#include "fem/CholmodSolver.h"
#include "fem/SoftBodyModel.h"

#include <stdexcept>

namespace soro::fem {

struct NewtonSettings {
    int maxIterations = 25;
    double residualTolerance = 1e-10;  // relative (see above)
    double correctionTolerance = 1e-9; // mm
    bool lineSearch = true;
    int loadSteps = 1;
};

struct NewtonReport {
    int iterations = 0;                  // over all load steps
    std::vector<double> residualHistory; // ||r||_2 before each iteration, then at the end (mN)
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
    // The factor of the last K assembled (by solve or factorAt).
    CholmodSolver& updFactor() { return solver_; }
    SparseAssembler& updMatrix() { return K_; }
    // Factorizations that fell back to the positive tangent approximation (the exact one was indefinite).
    int getPositiveTangentFactorizations() const { return positiveTangentFactorizations_; }
    const SoftBodyModel& getModel() const { return model_; }

private:
    NewtonReport solveFrom(Eigen::VectorXd& x, const Eigen::VectorXd& externalForce, NewtonReport& report);
    void factor(const Eigen::VectorXd& x, int iteration, const NewtonReport& report);
    double calcPotential(const Eigen::VectorXd& x, const Eigen::VectorXd& fext) const;

    const SoftBodyModel& model_;
    NewtonSettings settings_;
    SparseAssembler K_;
    CholmodSolver solver_;
    Eigen::VectorXd r_, dx_, trial_;
    int positiveTangentFactorizations_ = 0;
};

// "||r|| = 1.2e-3 mN" style list of a residual history, for messages.
std::string formatResidualHistory(const std::vector<double>& history);

}  // namespace soro::fem
