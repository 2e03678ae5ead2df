#pragma once
// Globalization of Newton's method, shared by the static and the implicit solvers (numerics layer):
//
// AdaptiveContinuation walks a parameter t from 0 to 1 (the fraction of the way from the load
// that holds the start state to the load of the sample) in pieces:
//   the first piece is 1/firstPieces; a piece whose solve fails is retried from the last converged
//   t at half the size; after a success the next piece is twice as large, never past t = 1;
//   exhausted when maxPieces pieces were tried (converged or not) or a piece would be smaller
//   than minPiece.
// It knows nothing of Newton: a caller solves the piece from the last converged state to
// getNextFraction(), then calls accept() or reject().
//
// iterateNewton solves G(x) = 0 from x by Newton's method with a backtracking line search:
//   J(x_i) dx = G(x_i),  x_{i+1} = x_i + a dx,  a = 1, 1/2, ... (at most 10 halvings)
// J = -dG/dx (or a positive definite approximation), factored by the system. The merit is
//   - the potential Phi where the system has one (G = -grad Phi): Armijo
//       Phi(x + a dx) <= Phi(x) - 1e-4 a G.dx + 1e3 eps |Phi|_mag
//     (|Phi|_mag: the size of the terms summed in Phi, the last term its round-off);
//   - otherwise (no potential: SOFA's corotational force, whose Jacobian is not symmetric and not
//     the positive definite tangent the system factors) the direction solves the exact Jacobian:
//     GMRES (fem/Gmres.h) on J_exact dx = G with the system's exact product J_exact v
//     (NewtonSystem::applyJacobian; finite differences of G are not accurate enough: the edge
//     frames of sliver elements turn so fast that a forward difference is 2 % off at its best
//     step on the Trunk), preconditioned by the factored tangent and started from its solution,
//     to ||G - J_exact dx|| <= max(1e-3 ||G||, tolerance / 10) (an inexact Newton direction), with the natural monotonicity test below measured against the
//     tangent's own correction ||J^-1 G(x)|| (descent: along the exact Newton direction every
//     ||P G|| decreases, P fixed). (The tangent alone converges linearly at large rotations; a
//     residual-norm merit crawls, sliver elements' forces dominating it.) With krylov off, or
//     without the product: Deuflhard's natural monotonicity test, the simplified Newton correction
//     with the factor at hand shrinks, ||J(x)^-1 G(x + a dx)|| <= (1 - a/4) ||dx||, or the trial
//     is converged.
// A trial state where an element is undefined (Phi = +inf, G throws InvertedElementError) is
// backed off like a rejected one. Convergence tests (from the StaticSolver of SOFA, plus a floor):
//   ||G|| <= tolerance, or a full step with ||dx||_inf <= correctionTolerance (mm), or
//   ||G|| <= 1e3 tolerance and the last iteration no longer halved it (the round-off floor).
#include <Eigen/Core>

#include <string>
#include <vector>

namespace soro::fem {

struct ContinuationSettings {
    int firstPieces = 1;    // the first piece is 1/firstPieces of the way
    int maxPieces = 256;    // budget: pieces tried, converged or not
    double minPiece = 1e-6; // smallest piece (fraction of the way)
};

class AdaptiveContinuation {
public:
    // Throws std::invalid_argument unless firstPieces >= 1, maxPieces >= 1, 0 < minPiece <= 1.
    explicit AdaptiveContinuation(ContinuationSettings settings);
    double getFraction() const { return fraction_; }  // the last converged t (0 at the start)
    double getPiece() const { return piece_; }        // size of the next piece
    double getNextFraction() const;                   // min(1, t + piece): where the next piece ends
    bool isDone() const { return fraction_ >= 1.0; }
    // Not done, and the budget is spent or the next piece is below minPiece.
    bool isExhausted() const;
    void accept();  // the piece converged: t = getNextFraction(), the next piece twice as large
    void reject();  // the piece failed: retried from t at half the size
    int getPiecesTaken() const { return taken_; }     // converged pieces
    int getPiecesRejected() const { return rejected_; }
    int getPiecesTried() const { return taken_ + rejected_; }
    double getSmallestPieceTried() const { return smallestTried_; }
    // "the load reached 37.5 % (t = 0.375) after 12 pieces (5 converged, 7 failed, the smallest
    // 0.000977 of the way)", for messages.
    std::string describe() const;

private:
    ContinuationSettings settings_;
    double fraction_ = 0, piece_ = 1, smallestTried_ = 1;
    int taken_ = 0, rejected_ = 0;
};

// The nonlinear system iterateNewton solves: G(x) = 0 on the free DOFs (3n vectors, fixed DOFs 0).
class NewtonSystem {
public:
    virtual ~NewtonSystem() = default;
    // G(x); throws InvertedElementError where an element is undefined.
    virtual void calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& G) = 0;
    // true when G = -grad Phi (then calcPotential is the merit).
    virtual bool hasPotential() const = 0;
    // Phi(x) (+inf where undefined) and, in magnitude, the size of the terms summed into it.
    virtual double calcPotential(const Eigen::VectorXd& x, double& magnitude) = 0;
    // Factors J(x) (positive definite), for the Newton iteration `iteration` (1-based). Throws
    // NewtonError when no positive definite tangent exists there.
    virtual void factorTangent(const Eigen::VectorXd& x, int iteration) = 0;
    // dx = J^-1 G with the last factor.
    virtual void solveTangent(const Eigen::VectorXd& G, Eigen::VectorXd& dx) = 0;
    // Jv = -(dG/dx)(x) v, the exact Jacobian along v (fixed DOFs 0); false when the system has no
    // such product (iterateNewton then keeps the factored tangent's directions).
    virtual bool applyJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& Jv) {
        (void)x, (void)v, (void)Jv;
        return false;
    }
};

struct NewtonIterationSettings {
    int maxIterations = 25;
    int minIterations = 0;             // iterations taken even when converged (1: at least one step)
    double tolerance = 0;              // on ||G||_2 (absolute, in G's unit)
    double correctionTolerance = 0;    // on ||dx||_inf
    bool lineSearch = true;
    bool krylov = true;                // without a potential: directions on the exact Jacobian by GMRES
};

enum class NewtonOutcome {
    Converged,
    IterationsExhausted,  // maxIterations taken without converging
    LineSearchFailed,     // no step along dx decreased the merit
    NotFinite,            // a residual that is NaN or infinite
    Undefined,            // an element undefined at an iterate (the message says which)
    TangentFailed,        // factorTangent threw NewtonError at an iteration > 1 (message kept)
};

struct NewtonIterationResult {
    NewtonOutcome outcome = NewtonOutcome::Converged;
    int iterations = 0;                   // Newton iterations taken
    std::vector<double> residualHistory;  // ||G|| before each iteration, then at the end
    int jacobianProducts = 0;             // finite-difference products with the exact Jacobian (GMRES)
    std::string message;                  // what went wrong (empty when converged)
    bool converged() const { return outcome == NewtonOutcome::Converged; }
};

// Newton from x (result in x, the last accepted iterate also when not converged). A NewtonError of
// the tangent at the first iteration (the start state itself has no positive definite tangent)
// propagates; later ones end the iteration with TangentFailed.
NewtonIterationResult iterateNewton(NewtonSystem& system, Eigen::VectorXd& x, const NewtonIterationSettings& settings);

}  // namespace soro::fem
