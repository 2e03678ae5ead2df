#pragma once
// The one derivative-check harness of the tetrahedral force fields (tests only).
//
// For a ForceField and positions x it compares
//   the force f(x)       with -dW/dx by central differences of the energy,
//   the stiffness K(x)   with -df/dx by central differences of the force,
// and reports max-norm errors relative to max|f| and max|K|. Central differences with step h have
// truncation error O(h^2 |W'''|) and round-off O(eps |W| / h): for elements of size L ~ 1 mm,
// strains ~ 0.1 and h = 1e-5 mm both are below 1e-9 relative, so a 1e-6 tolerance is a real test
// (a wrong term is O(1) relative) with three orders of margin.
#include "fem/ForceField.h"

#include <Eigen/Dense>
#include <algorithm>
#include <random>

namespace soro::fem::test {

// Dense assembly of element blocks (small meshes only).
class DenseSink : public ElementMatrixSink {
public:
    explicit DenseSink(Eigen::Index numDofs) : K(Eigen::MatrixXd::Zero(numDofs, numDofs)) {}
    void addElementMatrix(const Tet& nodes, const Mat12& Ke) override {
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) K.block<3, 3>(3 * nodes[a], 3 * nodes[b]) += Ke.block<3, 3>(3 * a, 3 * b);
    }
    Eigen::MatrixXd K;
};

// max |a - b| / max |b|: how far a is from the reference b, relative to its largest entry.
inline double relMax(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

inline Eigen::VectorXd calcForce(const ForceField& ff, const Eigen::VectorXd& x) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
    ff.addForce(x, f);
    return f;
}

inline Eigen::MatrixXd calcStiffness(const ForceField& ff, const Eigen::VectorXd& x) {
    DenseSink sink(x.size());
    ff.addStiffness(x, sink);
    return sink.K;
}

struct DerivativeErrors {
    double force = 0;      // max|f + dW/dx|_FD / max|f|
    double stiffness = 0;  // max|K + df/dx|_FD / max|K|
    double symmetry = 0;   // max|K - K^T| / max|K|
};

inline DerivativeErrors checkDerivatives(const ForceField& ff, const Eigen::VectorXd& x, double h) {
    const Eigen::VectorXd f = calcForce(ff, x);
    const Eigen::MatrixXd K = calcStiffness(ff, x);
    Eigen::VectorXd gradFD(x.size());
    Eigen::MatrixXd KFD(x.size(), x.size());
    Eigen::VectorXd xp = x;
    // Central differences, one DOF at a time
    for (Eigen::Index j = 0; j < x.size(); ++j) {
        xp(j) = x(j) + h;
        const double Wp = ff.calcEnergy(xp);
        const Eigen::VectorXd fp = calcForce(ff, xp);
        xp(j) = x(j) - h;
        const double Wm = ff.calcEnergy(xp);
        const Eigen::VectorXd fm = calcForce(ff, xp);
        xp(j) = x(j);
        gradFD(j) = (Wp - Wm) / (2 * h);
        KFD.col(j) = -(fp - fm) / (2 * h);
    }
    const double fScale = std::max(f.cwiseAbs().maxCoeff(), 1e-300);
    const double kScale = std::max(K.cwiseAbs().maxCoeff(), 1e-300);
    DerivativeErrors err;
    err.force = (f + gradFD).cwiseAbs().maxCoeff() / fScale;
    err.stiffness = (K - KFD).cwiseAbs().maxCoeff() / kScale;
    err.symmetry = (K - K.transpose()).cwiseAbs().maxCoeff() / kScale;
    return err;
}

// A uniformly random rotation (seeded generator), from a random unit quaternion.
inline Mat3 randomRotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0, 1);
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    return q.toRotationMatrix();
}

// x = Q (X + delta) + t: rest positions perturbed by uniform noise in [-amplitude, amplitude] mm,
// then rigidly rotated by a random rotation and translated.
inline Eigen::VectorXd randomDeformedState(const Eigen::VectorXd& X, double amplitude, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    const Mat3 Q = randomRotation(rng);
    const Vec3 t(u(rng), u(rng), u(rng));
    Eigen::VectorXd x(X.size());
    for (Eigen::Index i = 0; i < X.size() / 3; ++i) {
        const Vec3 p = X.segment<3>(3 * i) + amplitude * Vec3(u(rng), u(rng), u(rng));
        x.segment<3>(3 * i) = Q * p + t;
    }
    return x;
}

}  // namespace soro::fem::test
