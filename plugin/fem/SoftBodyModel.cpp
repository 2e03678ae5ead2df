#include "fem/SoftBodyModel.h"

namespace soro::fem {

double SoftBodyModel::calcStrainEnergy(const Eigen::VectorXd& x) const {
    double energy = 0;
    for (const ForceField* ff : forceFields) energy += ff->calcEnergy(x);
    if (restSpringStiffness.size())
        energy += 0.5 * (restSpringStiffness.array() * (x - restPositions).array().square()).sum();
    return energy;
}

void SoftBodyModel::calcInternalForce(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    f.setZero(size());
    for (const ForceField* ff : forceFields) ff->addForce(x, f);
    if (restSpringStiffness.size()) f.array() -= restSpringStiffness.array() * (x - restPositions).array();
}

void SoftBodyModel::assembleStiffness(const Eigen::VectorXd& x, double kScale, SparseAssembler& A, bool positive) const {
    A.setZero();
    for (const ForceField* ff : forceFields) {
        if (positive) ff->addPositiveStiffness(x, A);
        else ff->addStiffness(x, A);
    }
    if (restSpringStiffness.size()) A.addDiagonal(restSpringStiffness);
    if (kScale != 1.0) A.scale(kScale);
}

SparseAssembler SoftBodyModel::makeAssembler() const { return SparseAssembler(nodeCount, tetrahedra, fixedDofs); }

void SoftBodyModel::zeroFixed(Eigen::VectorXd& v) const {
    for (int dof : fixedDofs) v[dof] = 0;
}

}  // namespace soro::fem
