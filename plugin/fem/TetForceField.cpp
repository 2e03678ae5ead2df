#include "fem/TetForceField.h"

#include <Eigen/Eigenvalues>

namespace soro::fem {

double TetForceField::calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    elements_.checkSize(x.size(), "calcEnergy: x");
    // W = sum_e V0 psi(F_e)
    double W = 0;
    for (int e = 0; e < elements_.getNumElements(); ++e)
        W += elements_.getRest(e).volume * calcEnergyDensity(e, elements_.calcDeformationGradient(x, e));
    return W;
}

void TetForceField::addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const {
    elements_.checkSize(x.size(), "addForce: x");
    elements_.checkSize(f.size(), "addForce: f");
    // f_a -= V0 P g_a, element by element
    for (int e = 0; e < elements_.getNumElements(); ++e)
        elements_.addElementForce(e, calcFirstPiola(e, elements_.calcDeformationGradient(x, e)), f);
}

void TetForceField::addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    elements_.checkSize(x.size(), "addStiffness: x");
    // K_e = V0 B^T (dP/dF) B, handed to the sink element by element
    Mat12 Ke;
    for (int e = 0; e < elements_.getNumElements(); ++e) {
        calcElementStiffnessMatrix(e, elements_.calcDeformationGradient(x, e), Ke);
        K.addElementMatrix(elements_.getTet(e), Ke);
    }
}

void TetForceField::addForceAndStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f,
                                         ElementMatrixSink& K) const {
    elements_.checkSize(x.size(), "addForceAndStiffness: x");
    elements_.checkSize(f.size(), "addForceAndStiffness: f");
    // f_a -= V0 P g_a and K_e = V0 B^T (dP/dF) B, one F per element
    Mat3 P;
    Mat12 Ke;
    for (int e = 0; e < elements_.getNumElements(); ++e) {
        calcElementForceAndStiffness(e, elements_.calcDeformationGradient(x, e), P, Ke);
        elements_.addElementForce(e, P, f);
        K.addElementMatrix(elements_.getTet(e), Ke);
    }
}

void TetForceField::calcElementForceAndStiffness(int e, const Mat3& F, Mat3& P, Mat12& Ke) const {
    P = calcFirstPiola(e, F);
    calcElementStiffnessMatrix(e, F, Ke);
}

void TetForceField::calcElementStiffnessMatrix(int e, const Mat3& F, Mat12& Ke) const {
    elements_.calcElementStiffness(e, calcTangent(e, F), Ke);
}

std::vector<double> TetForceField::calcVonMisesStress(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    elements_.checkSize(x.size(), "calcVonMisesStress: x");
    std::vector<double> vm(elements_.getNumElements());
    for (int e = 0; e < elements_.getNumElements(); ++e)
        vm[e] = calcElementVonMises(e, elements_.calcDeformationGradient(x, e));
    return vm;
}

void projectOntoPositive(Mat12& Ke) {
    const Eigen::SelfAdjointEigenSolver<Mat12> eigen(Ke);
    const auto& l = eigen.eigenvalues();
    if (l.minCoeff() < -1e-12 * l.cwiseAbs().maxCoeff()) {
        const Mat12& V = eigen.eigenvectors();
        Ke.noalias() = V * l.cwiseMax(0.0).asDiagonal() * V.transpose();
        Ke = 0.5 * (Ke + Ke.transpose()).eval();
    }
}

}  // namespace soro::fem
