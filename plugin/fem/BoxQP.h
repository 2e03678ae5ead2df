#pragma once
// The actuation solve: a small dense strictly convex QP with bounds, solved exactly
// (numerics layer). Step 4 of the quasi-static step (design notes), Eq. 4-8 of the seed paper.
//
//   min_lambda  q(lambda) = 1/2 lambda^T W lambda - lambda^T b     s.t.  lo <= lambda <= hi
//
// W (m x m, m <= ~20) symmetric positive definite on the components that are not fixed (e.g.
// W_aa in mm/mN), b (e.g. delta_a_target - delta_a_free, mm), lo and hi per component (mN;
// -inf / +inf allowed). Its KKT conditions, with w = W lambda - b (e.g. the remaining
// displacement error, mm), are the actuator conditions:
//   lo < lambda_i < hi  =>  w_i = 0;    lambda_i = lo_i  =>  w_i >= 0;    lambda_i = hi_i  =>  w_i <= 0.
// A component with lo_i = hi_i is FIXED (an imposed-force actuator): lambda_i = lo_i, any w_i;
// it enters the others' equations through W but its row and column need not be definite.
// The solution is unique.
//
// Algorithm: primal active-set method on the bounds (Nocedal & Wright, Numerical Optimization,
// Alg. 16.3). The iterate stays feasible; the working set holds the fixed components and those at a
// bound. Each iteration minimises q over the free components (dense Cholesky of W_FF) and steps
// towards that minimiser until a free component reaches a bound (it joins the working set) or the
// minimiser is reached; there, the bound component with the most wrong-signed w_i (beyond
// 1e-14 x scale) leaves the working set, or the method stops.
// Termination: q is strictly convex and the bounds of distinct components are linearly
// independent; every component outside the working set lies strictly inside its bounds (a free
// component that reaches a bound is put in the working set), so the step after leaving a bound is
// nonzero and decreases q strictly. The working-set minimisers thus have strictly decreasing q, no
// working set recurs and at most 3^m are visited (in practice about one iteration per bound change).
// The cap maxIterations only guards against round-off; reaching it returns converged = false.
//
// Throws std::invalid_argument on size mismatches, non-finite W or b, NaN bounds, lo > hi,
// lo = +inf or hi = -inf, an asymmetric W (|W - W^T| > 1e-8 max|W|), and, if a Cholesky pivot of W
// restricted to the non-fixed components is <= pivotTolerance x trace, with
//   "W_aa is singular or not positive definite (linearly dependent actuators?): component 2 ...".
#include <Eigen/Core>
#include <vector>

namespace soro::fem {

enum class BoxQPBound { Free, Lower, Upper, Fixed };

struct BoxQPOptions {
    int maxIterations = 1000;
    double pivotTolerance = 1e-12;  // relative to the trace of W over the non-fixed components
    Eigen::VectorXd initialGuess;   // warm start (projected onto the box); empty: the projection of 0
};

struct BoxQPResult {
    Eigen::VectorXd lambda;           // the minimiser
    Eigen::VectorXd w;                // W lambda - b
    std::vector<BoxQPBound> bounds;   // per component: Free, at Lower, at Upper, or Fixed (lo = hi)
    int iterations = 0;               // minimisations over a working set
    double kktResidual = 0;           // max KKT violation of w over the non-fixed components (units of b)
    double scale = 0;                 // |b|_inf + |W|_inf |lambda|_inf, for relative tolerances
    bool converged = false;           // false only if maxIterations was reached
};

BoxQPResult solveBoxQP(const Eigen::Ref<const Eigen::MatrixXd>& W, const Eigen::Ref<const Eigen::VectorXd>& b,
                       const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi,
                       const BoxQPOptions& options = {});

// The KKT violation of lambda (with w = W lambda - b) under the bounds: max over the components of
// |w_i| if strictly inside, max(0, -w_i) at lo, max(0, w_i) at hi, 0 if fixed; infinite if lambda
// is outside [lo, hi].
double calcBoxQPResidual(const Eigen::Ref<const Eigen::VectorXd>& lambda, const Eigen::Ref<const Eigen::VectorXd>& w,
                         const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi);

}  // namespace soro::fem
