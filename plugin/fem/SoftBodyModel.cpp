#include "fem/SoftBodyModel.h"

#include "fem/TetForceField.h"

#include <Eigen/Geometry>

namespace soro::fem {

bool SoftBodyModel::hasPotential() const {
    for (const ForceField* ff : forceFields)
        if (!ff->hasPotential()) return false;
    return true;
}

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

void SoftBodyModel::calcForceDerivative(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& df) const {
    df.setZero(size());
    for (const ForceField* ff : forceFields) ff->addForceDerivative(x, v, df);
    if (restSpringStiffness.size()) df.array() -= restSpringStiffness.array() * v.array();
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

void SoftBodyModel::assembleNewtonStiffness(const Eigen::VectorXd& x, SparseAssembler& A, bool projected) const {
    A.setZero();
    // The blocks through a projection onto their positive parts.
    struct Projecting : ElementMatrixSink {
        ElementMatrixSink& out;
        explicit Projecting(ElementMatrixSink& sink) : out(sink) {}
        void addElementMatrix(const Tet& nodes, const Mat12& Ke) override {
            Mat12 projected = Ke;
            projectOntoPositive(projected);
            out.addElementMatrix(nodes, projected);
        }
    } projecting(A);
    for (const ForceField* ff : forceFields) ff->addNewtonStiffness(x, projected ? static_cast<ElementMatrixSink&>(projecting) : A);
    if (restSpringStiffness.size()) A.addDiagonal(restSpringStiffness);
}

void SoftBodyModel::assembleStiffnessAndForce(const Eigen::VectorXd& x, SparseAssembler& A, Eigen::VectorXd& f) const {
    A.setZero();
    f.setZero(size());
    for (const ForceField* ff : forceFields) ff->addForceAndStiffness(x, f, A);
    if (restSpringStiffness.size()) {
        A.addDiagonal(restSpringStiffness);
        f.array() -= restSpringStiffness.array() * (x - restPositions).array();
    }
}

SparseAssembler SoftBodyModel::makeAssembler() const { return SparseAssembler(nodeCount, tetrahedra, fixedDofs, couplings); }

void SoftBodyModel::zeroFixed(Eigen::VectorXd& v) const {
    for (int dof : fixedDofs) v[dof] = 0;
}

namespace {
// det [p1-p0, p2-p0, p3-p0] of the nodes of t in the 3n vector p.
double edgeDeterminant(const Eigen::VectorXd& p, const Tet& t) {
    const Vec3 p0 = p.segment<3>(3 * t[0]);
    const Vec3 e1 = p.segment<3>(3 * t[1]) - p0, e2 = p.segment<3>(3 * t[2]) - p0, e3 = p.segment<3>(3 * t[3]) - p0;
    return e1.dot(e2.cross(e3));
}
}  // namespace

int SoftBodyModel::findInvertedElement(const Eigen::VectorXd& x, double& J) const {
    for (size_t e = 0; e < tetrahedra.size(); ++e) {
        const double det = edgeDeterminant(x, tetrahedra[e]);
        if (det > 0) continue;
        J = det / edgeDeterminant(restPositions, tetrahedra[e]);
        return static_cast<int>(e);
    }
    return -1;
}

}  // namespace soro::fem
