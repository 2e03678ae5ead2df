#include "fem/BoxQP.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace soro::fem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void throwSingular(int component, double pivot, double trace) {
    std::ostringstream s;
    s << "W_aa is singular or not positive definite (linearly dependent actuators?): component " << component
      << " has Cholesky pivot " << pivot << " (trace " << trace << ")";
    throw std::invalid_argument(s.str());
}

// In-place lower Cholesky A = L L^T of W restricted to `index` (in that order); throws naming
// index[j] when the j-th pivot is <= minPivot.
Eigen::MatrixXd factorize(const Eigen::MatrixXd& W, const std::vector<int>& index, double minPivot, double trace) {
    const int k = static_cast<int>(index.size());
    Eigen::MatrixXd L(k, k);
    for (int j = 0; j < k; ++j)
        for (int i = j; i < k; ++i) L(i, j) = W(index[i], index[j]);
    for (int j = 0; j < k; ++j) {
        const double d = L(j, j) - L.row(j).head(j).squaredNorm();
        if (!(d > minPivot)) throwSingular(index[j], d, trace);
        L(j, j) = std::sqrt(d);
        for (int i = j + 1; i < k; ++i) L(i, j) = (L(i, j) - L.row(i).head(j).dot(L.row(j).head(j))) / L(j, j);
    }
    return L.triangularView<Eigen::Lower>();
}

void checkProblem(const Eigen::Ref<const Eigen::MatrixXd>& W, const Eigen::Ref<const Eigen::VectorXd>& b,
                  const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi) {
    const Eigen::Index m = b.size();
    if (W.rows() != m || W.cols() != m || lo.size() != m || hi.size() != m)
        throw std::invalid_argument("solveBoxQP: W is " + std::to_string(W.rows()) + "x" + std::to_string(W.cols()) +
                                    ", b, lo, hi have sizes " + std::to_string(m) + ", " + std::to_string(lo.size()) +
                                    ", " + std::to_string(hi.size()));
    if (!W.allFinite() || !b.allFinite()) throw std::invalid_argument("solveBoxQP: W or b is not finite");
    if (m > 0 && (W - W.transpose()).cwiseAbs().maxCoeff() > 1e-8 * W.cwiseAbs().maxCoeff())
        throw std::invalid_argument("solveBoxQP: W is not symmetric");
    for (Eigen::Index i = 0; i < m; ++i)
        if (!(lo[i] <= hi[i]) || lo[i] == kInf || hi[i] == -kInf)
            throw std::invalid_argument("solveBoxQP: component " + std::to_string(i) + " has bounds [" +
                                        std::to_string(lo[i]) + ", " + std::to_string(hi[i]) + "]");
}

}  // namespace

double calcBoxQPResidual(const Eigen::Ref<const Eigen::VectorXd>& lambda, const Eigen::Ref<const Eigen::VectorXd>& w,
                         const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi) {
    double r = 0;
    for (Eigen::Index i = 0; i < lambda.size(); ++i) {
        if (lambda[i] < lo[i] || lambda[i] > hi[i]) return kInf;
        if (lo[i] == hi[i]) continue;
        if (lambda[i] == lo[i])
            r = std::max(r, -w[i]);
        else if (lambda[i] == hi[i])
            r = std::max(r, w[i]);
        else
            r = std::max(r, std::abs(w[i]));
    }
    return r;
}

BoxQPResult solveBoxQP(const Eigen::Ref<const Eigen::MatrixXd>& W_, const Eigen::Ref<const Eigen::VectorXd>& b,
                       const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi,
                       const BoxQPOptions& options) {
    checkProblem(W_, b, lo, hi);
    const int m = static_cast<int>(b.size());
    const Eigen::MatrixXd W = 0.5 * (W_ + W_.transpose());
    BoxQPResult res;
    res.bounds.assign(m, BoxQPBound::Free);
    if (m == 0) {
        res.converged = true;
        return res;
    }

    // Fixed components; W over the others must be positive definite.
    std::vector<int> unfixed;
    for (int i = 0; i < m; ++i)
        if (lo[i] == hi[i])
            res.bounds[i] = BoxQPBound::Fixed;
        else
            unfixed.push_back(i);
    double trace = 0;
    for (int i : unfixed) trace += W(i, i);
    const double minPivot = options.pivotTolerance * std::abs(trace);
    factorize(W, unfixed, minPivot, trace);

    // Feasible start: the warm start (or 0) projected onto the box; components on a bound join the working set.
    if (options.initialGuess.size() != 0 && options.initialGuess.size() != m)
        throw std::invalid_argument("solveBoxQP: initial guess has size " + std::to_string(options.initialGuess.size()) +
                                    ", expected " + std::to_string(m));
    Eigen::VectorXd& lambda = res.lambda;
    lambda = options.initialGuess.size() == m ? options.initialGuess : Eigen::VectorXd::Zero(m);
    lambda = lambda.cwiseMax(lo).cwiseMin(hi);
    const auto joinIfOnBound = [&](int i) {
        if (lambda[i] <= lo[i]) {
            lambda[i] = lo[i];
            res.bounds[i] = BoxQPBound::Lower;
        } else if (lambda[i] >= hi[i]) {
            lambda[i] = hi[i];
            res.bounds[i] = BoxQPBound::Upper;
        }
    };
    for (int i : unfixed) joinIfOnBound(i);

    const double wNorm = W.cwiseAbs().rowwise().sum().maxCoeff();
    const auto calcScale = [&] { return b.cwiseAbs().maxCoeff() + wNorm * lambda.cwiseAbs().maxCoeff(); };
    std::vector<int> free;
    while (res.iterations < options.maxIterations) {
        ++res.iterations;
        free.clear();
        for (int i : unfixed)
            if (res.bounds[i] == BoxQPBound::Free) free.push_back(i);
        const int k = static_cast<int>(free.size());

        // Minimiser over the free components: W_FF lambda_F = b_F - W_FA lambda_A.
        Eigen::VectorXd p(k);
        if (k > 0) {
            Eigen::VectorXd lambdaA = lambda;
            for (int i : free) lambdaA[i] = 0;
            const Eigen::VectorXd wA = W * lambdaA;
            Eigen::VectorXd rhs(k);
            for (int r = 0; r < k; ++r) rhs[r] = b[free[r]] - wA[free[r]];
            const Eigen::MatrixXd L = factorize(W, free, minPivot, trace);
            const Eigen::VectorXd target =
                L.transpose().triangularView<Eigen::Upper>().solve(L.triangularView<Eigen::Lower>().solve(rhs));
            for (int r = 0; r < k; ++r) p[r] = target[r] - lambda[free[r]];
        }

        // Longest feasible step towards it (alpha <= 1); the components that block it.
        Eigen::VectorXd ratio = Eigen::VectorXd::Constant(k, kInf);
        for (int r = 0; r < k; ++r) {
            const int i = free[r];
            if (p[r] < 0 && lo[i] > -kInf) ratio[r] = (lo[i] - lambda[i]) / p[r];
            if (p[r] > 0 && hi[i] < kInf) ratio[r] = (hi[i] - lambda[i]) / p[r];
        }
        const double alpha = k > 0 ? std::clamp(ratio.minCoeff(), 0.0, 1.0) : 1.0;
        for (int r = 0; r < k; ++r) {
            const int i = free[r];
            lambda[i] = ratio[r] <= alpha ? (p[r] < 0 ? lo[i] : hi[i]) : lambda[i] + alpha * p[r];
            // Blocking components (and any pushed onto a bound by round-off) join the working set.
            joinIfOnBound(i);
        }
        if (alpha < 1) continue;

        // At the working-set minimiser: release the bound with the most wrong-signed w, or stop.
        const Eigen::VectorXd w = W * lambda - b;
        const double tolerance = 1e-14 * calcScale();
        int release = -1;
        double worst = tolerance;
        for (int i : unfixed) {
            const double violation = res.bounds[i] == BoxQPBound::Lower ? -w[i]
                                     : res.bounds[i] == BoxQPBound::Upper ? w[i]
                                                                          : 0;
            if (violation > worst) {
                worst = violation;
                release = i;
            }
        }
        if (release < 0) {
            res.converged = true;
            break;
        }
        res.bounds[release] = BoxQPBound::Free;
    }

    // Report.
    res.w = W * lambda - b;
    res.scale = calcScale();
    res.kktResidual = calcBoxQPResidual(lambda, res.w, lo, hi);
    return res;
}

}  // namespace soro::fem
