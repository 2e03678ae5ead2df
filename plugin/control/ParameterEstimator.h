#pragma once
// Recursive least squares on the parameters of a model that predicts the measurement (numerics,
// no scene): the estimator of control/AdaptiveObserver.h. At sample k the model predicts
// y_hat(theta_k) (r rows) and its sensitivity Phi = d y_hat / d theta (r x p) at theta_k; the
// measurement y has noise of standard deviation sigma per row (R = sigma^2 I). With the
// forgetting factor lambda (0 < lambda <= 1, memory about 1 / (1 - lambda) samples):
//
//   innovation   eps = y - y_hat,   S = Phi P Phi^T + R,   d^2 = eps^T S^-1 eps
//   outliers     d > gate max(1, d_typ): eps <- eps gate max(1, d_typ) / d  (a bounded change), d_typ
//                the RMS of the recent (gated) d, weighted by max(1 - lambda, 1/k) at sample k: a
//                lone spike is cut, a persistent model error (d large at every sample) is not
//                mistaken for one
//   information  Omega <- lambda Omega + Phi^T R^-1 Phi   (what the data of the window determine)
//   excitation   the directions v with v^T Omega v >= minExcitation v^T P0^-1 v (the window's data
//                pin them down sqrt(minExcitation) times better than the prior): eigenvectors of
//                D Omega D, D = P0^(1/2); the update is projected onto them, Pi = D V_E V_E^T D^-1;
//                none: no update (the robot at rest with too few measured rows for its parameters)
//   gain         K = P Phi^T S^-1,   step = Pi K eps, shortened to |D^-1 step|_inf <= maxStep (a trust
//                region in prior standard deviations: the model is linearized at theta_k, and a
//                first error of many millimetres would otherwise jump far beyond where that holds),
//                theta <- theta + step; a parameter beyond its bound is set to it and the others
//                to their best fit given it (theta_f -= P_fC P_CC^-1 (theta_C - bound_C)); P kept
//   covariance   P <- (P - K Phi P) / lambda, its eigenvalues relative to P0 (of D^-1 P D^-1)
//                capped at 1: the forgetting never makes the estimate less certain than the
//                prior (no covariance wind-up while the data do not excite a direction)
//
// This is the exponentially weighted RLS of Ljung & Söderström (1983), Sec. 2.6, on the
// model linearized at the current estimate at every sample (the recursive Gauss-Newton /
// extended Kalman filter on constant parameters), with innovation gating and a bounded covariance.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace soro {

struct ParameterEstimatorSettings {
    Eigen::VectorXd initial;      // theta_0 (p)
    Eigen::VectorXd uncertainty;  // prior standard deviations (p, > 0): P0 = diag(uncertainty^2)
    Eigen::VectorXd lower, upper; // bounds (p)
    double measurementNoise = 0.1;   // sigma per row
    double forgetting = 0.99;        // lambda
    double minExcitation = 100;      // of Omega relative to P0^-1
    double outlierGate = 5;          // on d
    double maxStep = 0.2;            // per update, in prior standard deviations
};

// What one update did.
struct ParameterUpdate {
    Eigen::VectorXd theta;         // after the update (p)
    Eigen::VectorXd sigma;         // sqrt(diag P) after it (p)
    Eigen::VectorXd innovation;    // eps before gating (r)
    double normalizedInnovation = 0;  // d
    int excitedDirections = 0;     // of p (0: no update)
    bool outlier = false;          // d > gate max(1, d_typ): the innovation was scaled down
    bool stepLimited = false;      // the step was shortened to maxStep
    std::vector<bool> atBound;     // per parameter: clamped to its bound at this update
};

class ParameterEstimator {
public:
    // Throws std::invalid_argument on inconsistent sizes or values out of range.
    explicit ParameterEstimator(ParameterEstimatorSettings settings);
    const Eigen::VectorXd& getTheta() const { return theta_; }
    const Eigen::MatrixXd& getCovariance() const { return P_; }
    // One sample: the measurement y, the prediction y_hat(theta) and Phi (r x p) at the current theta.
    ParameterUpdate update(const Eigen::VectorXd& y, const Eigen::VectorXd& predicted, const Eigen::MatrixXd& Phi);

private:
    ParameterEstimatorSettings settings_;
    Eigen::VectorXd theta_;
    Eigen::MatrixXd P_, Omega_;
    double typicalInnovation_ = 1;  // d_typ
    long updates_ = 0;
};

}  // namespace soro
