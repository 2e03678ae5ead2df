// The recursive-least-squares parameter estimator (control/ParameterEstimator.h), on linear models
// y = Phi_k theta_true + noise (the prediction is Phi_k theta_k). Checks against independent
// references: the batch regularized least-squares solution and its covariance (forgetting 1, no
// gate, no trust region); no update without excitation (and no covariance wind-up); no drift along
// a direction the regressor does not see; an outlier changes theta by at most what a gated
// innovation can; a parameter whose truth is out of bounds ends at its bound; the trust region;
// bad settings.
#include "control/ParameterEstimator.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using namespace soro;

namespace {

constexpr int kRows = 3, kParams = 4;

Eigen::VectorXd vec(std::initializer_list<double> values) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (double x : values) v[i++] = x;
    return v;
}

ParameterEstimatorSettings wideSettings() {
    ParameterEstimatorSettings s;
    s.initial = vec({0.5, -0.3, 1.0, 0.2});
    s.uncertainty = vec({2.0, 1.0, 3.0, 0.5});
    s.lower = Eigen::VectorXd::Constant(kParams, -1e6);
    s.upper = Eigen::VectorXd::Constant(kParams, 1e6);
    s.measurementNoise = 0.05;
    s.forgetting = 1;
    s.minExcitation = 1e-9;
    s.outlierGate = 1e12;
    s.maxStep = 1e12;
    return s;
}

// The same with the AdaptiveObserver's guards at their defaults (excitation test, gate, trust
// region) and a forgetting factor.
ParameterEstimatorSettings guardedSettings(double forgetting) {
    ParameterEstimatorSettings s = wideSettings();
    s.forgetting = forgetting;
    s.minExcitation = 100;
    s.outlierGate = 5;
    s.maxStep = 0.2;
    return s;
}

const Eigen::VectorXd kTruth = vec({1.2, -0.7, 2.1, 0.45});

Eigen::MatrixXd randomRegressor(std::mt19937_64& rng, int rows = kRows, int cols = kParams) {
    std::normal_distribution<double> n(0, 1);
    Eigen::MatrixXd Phi(rows, cols);
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) Phi(i, j) = n(rng);
    return Phi;
}

Eigen::VectorXd noise(std::mt19937_64& rng, double sigma, int rows = kRows) {
    std::normal_distribution<double> n(0, sigma);
    Eigen::VectorXd e(rows);
    for (int i = 0; i < rows; ++i) e[i] = n(rng);
    return e;
}

// The batch (prior-regularized) weighted least squares over a set of samples.
struct Batch {
    Eigen::MatrixXd information;  // P0^-1 + sum Phi^T Phi / s^2
    Eigen::VectorXd rhs;          // sum Phi^T (y - Phi theta0) / s^2
    explicit Batch(const ParameterEstimatorSettings& s)
        : information(Eigen::MatrixXd(s.uncertainty.array().square().inverse().matrix().asDiagonal())), rhs(Eigen::VectorXd::Zero(s.initial.size())) {}
    void add(const Eigen::MatrixXd& Phi, const Eigen::VectorXd& y, const ParameterEstimatorSettings& s) {
        const double s2 = s.measurementNoise * s.measurementNoise;
        information += Phi.transpose() * Phi / s2;
        rhs += Phi.transpose() * (y - Phi * s.initial) / s2;
    }
    Eigen::VectorXd theta(const ParameterEstimatorSettings& s) const { return s.initial + information.ldlt().solve(rhs); }
    Eigen::MatrixXd covariance() const { return information.inverse(); }
};

}  // namespace

TEST(ParameterEstimator, ConvergesToTheBatchLeastSquaresOnALinearModel) {
    const ParameterEstimatorSettings s = wideSettings();
    ParameterEstimator estimator(s);
    Batch batch(s);
    std::mt19937_64 rng(12345);
    const int samples = 300;
    ParameterUpdate last;
    for (int k = 0; k < samples; ++k) {
        const Eigen::MatrixXd Phi = randomRegressor(rng);
        const Eigen::VectorXd y = Phi * kTruth + noise(rng, s.measurementNoise);
        last = estimator.update(y, Phi * estimator.getTheta(), Phi);
        batch.add(Phi, y, s);
        EXPECT_FALSE(last.outlier);
        EXPECT_FALSE(last.stepLimited);
        ASSERT_GE(last.excitedDirections, kRows) << "sample " << k;
        // The Kalman/RLS recursion is the batch solution at every sample, not only at the end.
        const Eigen::VectorXd reference = batch.theta(s);
        ASSERT_LE((last.theta - reference).norm(), 1e-9 * reference.norm()) << "sample " << k;
    }
    EXPECT_EQ(last.excitedDirections, kParams);
    const Eigen::VectorXd reference = batch.theta(s);
    const Eigen::MatrixXd covariance = batch.covariance();
    const Eigen::VectorXd sigma = covariance.diagonal().cwiseSqrt();
    EXPECT_LE((estimator.getTheta() - reference).norm(), 1e-9 * reference.norm());
    EXPECT_LE((estimator.getCovariance() - covariance).norm(), 1e-9 * covariance.norm());
    for (int i = 0; i < kParams; ++i) {
        EXPECT_NEAR(last.sigma[i], sigma[i], 1e-9 * sigma[i]) << "parameter " << i;
        // Within a few standard deviations of the truth (4 sigma: a 6e-5 chance per parameter).
        EXPECT_LE(std::abs(last.theta[i] - kTruth[i]), 4 * sigma[i]) << "parameter " << i;
        EXPECT_FALSE(last.atBound[static_cast<size_t>(i)]);
    }
    // The data shrink the uncertainty as sigma / sqrt(samples * rows per parameter) for unit regressors.
    EXPECT_LT(sigma.maxCoeff(), 3 * s.measurementNoise / std::sqrt(double(samples)));
}

TEST(ParameterEstimator, NoExcitationNoUpdate) {
    for (const double scale : {0.0, 1e-4}) {  // an identically zero regressor; a regressor below minExcitation
        ParameterEstimatorSettings s = guardedSettings(0.9);
        ParameterEstimator estimator(s);
        const Eigen::VectorXd theta0 = estimator.getTheta();
        const Eigen::MatrixXd P0 = estimator.getCovariance();
        std::mt19937_64 rng(7);
        // Largest possible information of the window, relative to the prior: scale^2 |Phi D|^2 / s^2 / (1 - lambda).
        for (int k = 0; k < 2000; ++k) {
            Eigen::MatrixXd Phi = scale * randomRegressor(rng).cwiseMin(1.0).cwiseMax(-1.0);
            const Eigen::VectorXd y = Phi * kTruth + noise(rng, s.measurementNoise) + Eigen::VectorXd::Constant(kRows, 0.3);
            const ParameterUpdate u = estimator.update(y, Phi * estimator.getTheta(), Phi);
            ASSERT_EQ(u.excitedDirections, 0) << "scale " << scale << " sample " << k;
            ASSERT_EQ(u.theta, theta0);
            ASSERT_EQ(estimator.getCovariance(), P0);
            ASSERT_FALSE(u.stepLimited);
            for (int i = 0; i < kParams; ++i) {
                ASSERT_LE(u.sigma[i], s.uncertainty[i]);
                ASSERT_FALSE(u.atBound[static_cast<size_t>(i)]);
            }
        }
    }
}

TEST(ParameterEstimator, UnexcitedDirectionDoesNotDrift) {
    ParameterEstimatorSettings s = guardedSettings(0.98);
    ParameterEstimator estimator(s);
    std::mt19937_64 rng(99);
    const Eigen::MatrixXd Phi = randomRegressor(rng);  // rank 3 for 4 parameters: the robot at rest
    const Eigen::VectorXd& D = s.uncertainty;
    // The null direction of Omega in the D-scaled metric: Phi D n = 0.
    const Eigen::MatrixXd PhiD = Phi * D.asDiagonal();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(PhiD, Eigen::ComputeFullV);
    ASSERT_GT(svd.singularValues()[kRows - 1], 1e-3 * svd.singularValues()[0]);
    const Eigen::VectorXd n = svd.matrixV().col(kParams - 1);
    ASSERT_LT((PhiD * n).norm(), 1e-12 * PhiD.norm());
    auto nullComponent = [&](const Eigen::VectorXd& theta) { return n.dot(D.cwiseInverse().asDiagonal() * theta); };
    const double initialNull = nullComponent(estimator.getTheta());

    int firstFullyExcited = -1;
    const int samples = 1500;
    Eigen::VectorXd meanResidual = Eigen::VectorXd::Zero(kRows);
    int averaged = 0;
    for (int k = 0; k < samples; ++k) {
        const Eigen::VectorXd y = Phi * kTruth + noise(rng, s.measurementNoise);
        const ParameterUpdate u = estimator.update(y, Phi * estimator.getTheta(), Phi);
        ASSERT_LE(u.excitedDirections, kRows) << "sample " << k;
        if (u.excitedDirections == kRows && firstFullyExcited < 0) firstFullyExcited = k;
        if (firstFullyExcited >= 0) ASSERT_EQ(u.excitedDirections, kRows) << "sample " << k;
        ASSERT_NEAR(nullComponent(u.theta), initialNull, 1e-12 * (1 + std::abs(initialNull))) << "sample " << k;
        // No covariance wind-up along the unexcited direction: it stays at the prior (eigenvalues of D^-1 P D^-1 <= 1).
        const Eigen::MatrixXd relative = D.cwiseInverse().asDiagonal() * estimator.getCovariance() * D.cwiseInverse().asDiagonal();
        ASSERT_LE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(relative).eigenvalues().maxCoeff(), 1 + 1e-12) << "sample " << k;
        for (int i = 0; i < kParams; ++i) ASSERT_LE(u.sigma[i], D[i] * (1 + 1e-12));
        if (k >= samples - 500) {
            meanResidual += Phi * (u.theta - kTruth);
            ++averaged;
        }
    }
    ASSERT_GE(firstFullyExcited, 0);
    EXPECT_LT(firstFullyExcited, 200);
    const Eigen::MatrixXd relative = D.cwiseInverse().asDiagonal() * estimator.getCovariance() * D.cwiseInverse().asDiagonal();
    EXPECT_NEAR(n.dot(relative * n), 1.0, 1e-9);
    // The excited part converges: the prediction error Phi (theta - truth) of a window of 1 / (1 - lambda) = 50 samples
    // of 3 rows has a standard deviation of about s / sqrt(50) per row; averaged over 500 samples it is smaller still.
    const double windowSigma = s.measurementNoise * std::sqrt((1 - s.forgetting) / (1 + s.forgetting));
    const Eigen::VectorXd finalResidual = Phi * (estimator.getTheta() - kTruth);
    EXPECT_LT(finalResidual.cwiseAbs().maxCoeff(), 5 * windowSigma * std::sqrt(double(kRows)));
    EXPECT_LT((meanResidual / averaged).cwiseAbs().maxCoeff(), 2 * windowSigma);
}

TEST(ParameterEstimator, OutlierMakesABoundedChange) {
    ParameterEstimatorSettings s = guardedSettings(0.99);
    ParameterEstimator estimator(s);
    std::mt19937_64 rng(2024);
    // d_typ as documented: the RMS of the gated d weighted by max(1 - lambda, 1/k), from 1.
    double typical = 1;
    long seen = 0;
    auto track = [&](const ParameterUpdate& u) {
        const double gate = s.outlierGate * std::max(1.0, typical);
        const double used = std::min(u.normalizedInnovation, gate);
        const double weight = std::max(1 - s.forgetting, 1.0 / static_cast<double>(++seen));
        typical = std::sqrt((1 - weight) * typical * typical + weight * used * used);
    };
    // The first samples move theta by at most maxStep prior sigmas each: their innovations are large and
    // (rightly) gated while the estimate converges; the last 500 clean samples are not outliers.
    for (int k = 0; k < 1500; ++k) {
        const Eigen::MatrixXd Phi = randomRegressor(rng);
        const Eigen::VectorXd y = Phi * kTruth + noise(rng, s.measurementNoise);
        const ParameterUpdate u = estimator.update(y, Phi * estimator.getTheta(), Phi);
        if (k >= 1000) ASSERT_FALSE(u.outlier) << "sample " << k;
        track(u);
    }
    ASSERT_LT((estimator.getTheta() - kTruth).cwiseAbs().maxCoeff(), 0.02);

    const Eigen::MatrixXd Phi = randomRegressor(rng);
    Eigen::VectorXd y = Phi * kTruth + noise(rng, s.measurementNoise);
    y[1] += 1000 * s.measurementNoise;
    const Eigen::VectorXd before = estimator.getTheta();
    const Eigen::MatrixXd P = estimator.getCovariance();
    const Eigen::VectorXd predicted = Phi * before;
    const Eigen::VectorXd eps = y - predicted;
    Eigen::MatrixXd S = Phi * P * Phi.transpose();
    S.diagonal().array() += s.measurementNoise * s.measurementNoise;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    const Eigen::MatrixXd K = P * Phi.transpose() * llt.solve(Eigen::MatrixXd::Identity(kRows, kRows));
    const double d = std::sqrt(eps.dot(llt.solve(eps)));
    const double gate = s.outlierGate * std::max(1.0, typical);
    ASSERT_GT(d, 100 * gate);

    const ParameterUpdate u = estimator.update(y, predicted, Phi);
    EXPECT_TRUE(u.outlier);
    EXPECT_NEAR(u.normalizedInnovation, d, 1e-9 * d);
    EXPECT_EQ(u.innovation, eps);
    EXPECT_EQ(u.excitedDirections, kParams);
    const Eigen::VectorXd change = u.theta - before;
    // Any innovation with eps^T S^-1 eps = gate^2, eps = L z with |z| = gate, moves theta by K L z: at most gate |K L|_2.
    const Eigen::MatrixXd KL = K * llt.matrixL().toDenseMatrix();
    const double bound = gate * Eigen::JacobiSVD<Eigen::MatrixXd>(KL).singularValues()[0];
    EXPECT_LE(change.norm(), bound * (1 + 1e-9));
    // The gated step is the RLS step of the innovation scaled to gate / d (no trust region, no bound at play here).
    EXPECT_FALSE(u.stepLimited);
    EXPECT_LE((change - K * eps * (gate / d)).norm(), 1e-9 * change.norm());
    // Much smaller than the unguarded step.
    const Eigen::VectorXd unguarded = K * eps;
    EXPECT_LT(change.norm(), 0.01 * unguarded.norm());
    EXPECT_LT((u.theta - kTruth).cwiseAbs().maxCoeff(), 0.05);

    // A clean sample after the spike is not an outlier.
    const Eigen::MatrixXd Phi2 = randomRegressor(rng);
    const ParameterUpdate next = estimator.update(Phi2 * kTruth + noise(rng, s.measurementNoise), Phi2 * estimator.getTheta(), Phi2);
    EXPECT_FALSE(next.outlier);
}

// A parameter whose truth is beyond its bound ends at the bound, flagged, and the others at their best fit given
// it (the conditional mean; with correlated regressors not the free parts of the unconstrained estimate). The gate
// and the trust region are disabled so that only the bound is at play.
TEST(ParameterEstimator, ParameterAtItsBoundIsFlaggedAndHeld) {
    ParameterEstimatorSettings s = wideSettings();
    const double upper = 1.5;  // the truth of parameter 2 (2.1) is above it
    s.upper[2] = upper;
    s.forgetting = 1;
    s.minExcitation = 100;
    ParameterEstimator estimator(s);
    std::mt19937_64 rng(31);
    // Correlated columns: the best fit of the others depends on where parameter 2 is held.
    Eigen::MatrixXd mix = Eigen::MatrixXd::Identity(kParams, kParams);
    mix(2, 0) = 0.6;
    mix(2, 3) = -0.5;
    mix(1, 3) = 0.3;
    const int samples = 3000;
    std::vector<Eigen::MatrixXd> Phis;
    std::vector<Eigen::VectorXd> ys;
    ParameterUpdate u;
    for (int k = 0; k < samples; ++k) {
        const Eigen::MatrixXd Phi = randomRegressor(rng) * mix;
        const Eigen::VectorXd y = Phi * kTruth + noise(rng, s.measurementNoise);
        u = estimator.update(y, Phi * estimator.getTheta(), Phi);
        Phis.push_back(Phi);
        ys.push_back(y);
    }
    EXPECT_EQ(u.theta[2], upper);
    EXPECT_EQ(estimator.getTheta()[2], upper);
    for (int i = 0; i < kParams; ++i) EXPECT_EQ(u.atBound[static_cast<size_t>(i)], i == 2) << "parameter " << i;
    for (int i = 0; i < kParams; ++i) {
        EXPECT_LE(estimator.getTheta()[i], s.upper[i]);
        EXPECT_GE(estimator.getTheta()[i], s.lower[i]);
    }

    // Best fit of the other parameters with parameter 2 held at its bound: the prior-regularized least squares on
    // the free columns of y - Phi_2 upper.
    const int free[] = {0, 1, 3};
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(3);
    const double s2 = s.measurementNoise * s.measurementNoise;
    for (int a = 0; a < 3; ++a) A(a, a) = 1 / (s.uncertainty[free[a]] * s.uncertainty[free[a]]);
    Batch unconstrained(s);
    for (size_t k = 0; k < Phis.size(); ++k) {
        Eigen::MatrixXd Pf(kRows, 3);
        for (int a = 0; a < 3; ++a) Pf.col(a) = Phis[k].col(free[a]);
        Eigen::VectorXd r = ys[k] - Phis[k].col(2) * upper;
        for (int a = 0; a < 3; ++a) r -= Pf.col(a) * s.initial[free[a]];
        A += Pf.transpose() * Pf / s2;
        b += Pf.transpose() * r / s2;
        unconstrained.add(Phis[k], ys[k], s);
    }
    Eigen::VectorXd constrained = A.ldlt().solve(b);
    for (int a = 0; a < 3; ++a) constrained[a] += s.initial[free[a]];
    const Eigen::VectorXd free0 = unconstrained.theta(s);
    // The constrained fit's own standard deviations: sqrt(diag A^-1), a few 1e-4.
    const Eigen::VectorXd fitSigma = A.inverse().diagonal().cwiseSqrt();
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(u.theta[free[a]], constrained[a], 3 * fitSigma[a])
            << "parameter " << free[a] << ": best fit given the clamped parameter " << constrained[a] << ", unconstrained estimate "
            << free0[free[a]];
}

TEST(ParameterEstimator, TrustRegionLimitsTheStep) {
    ParameterEstimatorSettings s = wideSettings();
    s.maxStep = 0.2;
    s.minExcitation = 1;
    s.outlierGate = 1e12;  // the trust region alone: a first error of many prior sigma would otherwise be gated first
    ParameterEstimator estimator(s);
    std::mt19937_64 rng(5);
    const Eigen::MatrixXd Phi = randomRegressor(rng, kParams, kParams);  // full rank: all directions excited at once
    const Eigen::VectorXd target = s.initial + 10 * s.uncertainty.cwiseProduct(vec({1, -1, 0.5, 2}));
    const Eigen::VectorXd y = Phi * target;
    const Eigen::VectorXd predicted = Phi * estimator.getTheta();
    const Eigen::MatrixXd P = estimator.getCovariance();
    Eigen::MatrixXd S = Phi * P * Phi.transpose();
    S.diagonal().array() += s.measurementNoise * s.measurementNoise;
    const Eigen::VectorXd eps = y - predicted;
    const Eigen::VectorXd full = P * Phi.transpose() * S.ldlt().solve(eps);
    const Eigen::VectorXd& D = s.uncertainty;
    ASSERT_GT(full.cwiseQuotient(D).cwiseAbs().maxCoeff(), 10 * s.maxStep);

    const Eigen::VectorXd before = estimator.getTheta();
    const ParameterUpdate u = estimator.update(y, predicted, Phi);
    EXPECT_FALSE(u.outlier);
    EXPECT_TRUE(u.stepLimited);
    EXPECT_EQ(u.excitedDirections, kParams);
    const Eigen::VectorXd step = u.theta - before;
    EXPECT_NEAR(step.cwiseQuotient(D).cwiseAbs().maxCoeff(), s.maxStep, 1e-12);
    // Shortened, not turned: parallel to the full RLS step.
    const double scale = s.maxStep / full.cwiseQuotient(D).cwiseAbs().maxCoeff();
    EXPECT_LE((step - scale * full).norm(), 1e-12 * full.norm());

    // A small innovation is not limited.
    const Eigen::VectorXd small = Phi * (estimator.getTheta() + 1e-3 * D);
    const ParameterUpdate v = estimator.update(small, Phi * estimator.getTheta(), Phi);
    EXPECT_FALSE(v.stepLimited);
    EXPECT_LE((v.theta - estimator.getTheta()).cwiseQuotient(D).cwiseAbs().maxCoeff(), s.maxStep);
}

// A persistent model error (an unmodelled offset of 20 sigma on every row: d about 35 at every sample) is not an
// outlier once d_typ, the exponentially weighted RMS of the recent d, has followed it.
// With forgetting 1 too (d_typ then a running mean).
TEST(ParameterEstimator, PersistentModelErrorIsNotAnOutlier) {
    for (const double lambda : {0.99, 1.0}) {
        ParameterEstimatorSettings s = guardedSettings(lambda);
        ParameterEstimator estimator(s);
        std::mt19937_64 rng(77);
        const Eigen::VectorXd offset = Eigen::VectorXd::Constant(kRows, 20 * s.measurementNoise);
        int outliers = 0;
        double meanD = 0;
        const int samples = 3000, tail = 500;
        for (int k = 0; k < samples; ++k) {
            const Eigen::MatrixXd Phi = randomRegressor(rng);
            const Eigen::VectorXd y = Phi * kTruth + offset + noise(rng, s.measurementNoise);
            const ParameterUpdate u = estimator.update(y, Phi * estimator.getTheta(), Phi);
            if (k >= samples - tail) {
                outliers += u.outlier ? 1 : 0;
                meanD += u.normalizedInnovation / tail;
            }
        }
        // The offset is not absorbed by theta (a random regressor): the error stays many times the gate.
        ASSERT_GT(meanD, 3 * s.outlierGate) << "forgetting " << lambda;
        EXPECT_EQ(outliers, 0) << "forgetting " << lambda << ": " << outliers << " of the last " << tail << " samples of a persistent error gated";
    }
}

TEST(ParameterEstimator, BadSettingsThrow) {
    const ParameterEstimatorSettings good = wideSettings();
    EXPECT_NO_THROW(ParameterEstimator{good});
    auto throws = [](ParameterEstimatorSettings s) { EXPECT_THROW(ParameterEstimator{s}, std::invalid_argument); };
    {
        ParameterEstimatorSettings s = good;
        s.initial = Eigen::VectorXd();
        s.uncertainty = s.lower = s.upper = Eigen::VectorXd();
        throws(s);
    }
    {
        ParameterEstimatorSettings s = good;
        s.uncertainty = vec({1, 1, 1});
        throws(s);
    }
    {
        ParameterEstimatorSettings s = good;
        s.lower = vec({0, 0, 0, 0, 0});
        throws(s);
    }
    {
        ParameterEstimatorSettings s = good;
        s.upper = vec({1, 1});
        throws(s);
    }
    for (double bad : {0.0, -1.0}) {
        ParameterEstimatorSettings s = good;
        s.uncertainty[1] = bad;
        throws(s);
    }
    {
        ParameterEstimatorSettings s = good;
        s.lower[3] = 2;
        s.upper[3] = 1;
        throws(s);
    }
    for (double lambda : {0.0, -0.5, 1.0000001, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
        ParameterEstimatorSettings s = good;
        s.forgetting = lambda;
        throws(s);
    }
    for (double bad : {0.0, -0.1}) {
        ParameterEstimatorSettings s = good;
        s.maxStep = bad;
        throws(s);
        s = good;
        s.measurementNoise = bad;
        throws(s);
    }

    ParameterEstimator estimator(good);
    const Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(kRows, kParams);
    const Eigen::VectorXd y = Eigen::VectorXd::Ones(kRows);
    EXPECT_THROW(estimator.update(y, Eigen::VectorXd::Ones(kRows + 1), Phi), std::invalid_argument);
    EXPECT_THROW(estimator.update(y, y, Eigen::MatrixXd::Identity(kRows + 1, kParams)), std::invalid_argument);
    EXPECT_THROW(estimator.update(y, y, Eigen::MatrixXd::Identity(kRows, kParams + 1)), std::invalid_argument);
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        Eigen::VectorXd yBad = y;
        yBad[1] = bad;
        EXPECT_THROW(estimator.update(yBad, y, Phi), std::invalid_argument);
        EXPECT_THROW(estimator.update(y, yBad, Phi), std::invalid_argument);
        Eigen::MatrixXd PhiBad = Phi;
        PhiBad(2, 0) = bad;
        EXPECT_THROW(estimator.update(y, y, PhiBad), std::invalid_argument);
    }
    // A throwing update leaves the estimator as it was.
    EXPECT_EQ(estimator.getTheta(), good.initial);
    EXPECT_EQ(estimator.getCovariance(), Eigen::MatrixXd(good.uncertainty.array().square().matrix().asDiagonal()));
}
