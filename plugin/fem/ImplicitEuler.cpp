#include "fem/ImplicitEuler.h"

#include "fem/TetForceField.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace soro::fem {

ImplicitEuler::ImplicitEuler(const SoftBodyModel& model, ImplicitEulerSettings settings)
    : model_(model), settings_(settings), A_(model.makeAssembler()) {
    if (!model.hasMass()) throw std::invalid_argument("the body has no mass (add a UniformMass or MeshMatrixMass)");
    if (settings_.newtonIterations < 1) throw std::invalid_argument("newtonIterations must be >= 1");
    if (model.consistentMass && !model.consistentMass->isLumped()) {
        // The consistent mass is assembled once into a copy of the pattern (A = a M + b K reuses it).
        consistentMass_ = std::make_unique<SparseAssembler>(A_);
        consistentMass_->setZero();
        model.consistentMass->addMassMatrix(*consistentMass_);
    }
}

Eigen::VectorXd ImplicitEuler::applyMass(const Eigen::VectorXd& v) const {
    Eigen::VectorXd free = v;
    model_.zeroFixed(free);
    Eigen::VectorXd Mv;
    if (consistentMass_) Mv = consistentMass_->getUpperView().selfadjointView<Eigen::Upper>() * free;
    else Mv = model_.lumpedMass.cwiseProduct(free);
    model_.zeroFixed(Mv);
    return Mv;
}

double ImplicitEuler::calcTotalEnergy(const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                                      const Eigen::VectorXd& externalForce) const {
    Eigen::VectorXd fext = externalForce;
    model_.zeroFixed(fext);
    return 0.5 * v.dot(applyMass(v)) + model_.calcStrainEnergy(x) - fext.dot(x);
}

void ImplicitEuler::setPointMasses(std::vector<PointMass> masses) {
    for (const PointMass& p : masses) {
        if (!(p.mass >= 0)) throw std::invalid_argument("a point mass must be >= 0 kg, got " + std::to_string(p.mass));
        if (!(std::abs(p.direction.norm() - 1) < 1e-9)) throw std::invalid_argument("a point mass's direction must be a unit vector");
        for (int node : p.nodes) {
            if (node < 0 || 3 * node + 2 >= A_.size()) throw std::invalid_argument("a point mass's node " + std::to_string(node) + " is out of range");
            for (int axis = 0; axis < 3; ++axis)
                if (A_.isFixed(3 * node + axis))
                    throw std::invalid_argument("a point mass's node " + std::to_string(node) + " is fixed: the mass would not move with the point");
        }
    }
    pointMasses_ = std::move(masses);
}

Eigen::VectorXd ImplicitEuler::applyPointMasses(const Eigen::VectorXd& u) const {
    // M_p u = m w_a d (d . sum_b w_b u_b) on each node a.
    Eigen::VectorXd out = Eigen::VectorXd::Zero(u.size());
    for (const PointMass& p : pointMasses_) {
        Vec3 pointMotion = Vec3::Zero();
        for (int a = 0; a < 4; ++a) pointMotion += p.weights[a] * u.segment<3>(3 * p.nodes[a]);
        const Vec3 force = p.mass * p.direction.dot(pointMotion) * p.direction;
        for (int a = 0; a < 4; ++a) out.segment<3>(3 * p.nodes[a]) += p.weights[a] * force;
    }
    return out;
}

void ImplicitEuler::addMassAndDamping(double h) {
    const double massFactor = 1.0 / (h * h) + settings_.rayleighMass / h, stiffnessFactor = 1.0 + settings_.rayleighStiffness / h;
    A_.scale(stiffnessFactor);
    if (consistentMass_) A_.addScaled(massFactor, *consistentMass_);
    else A_.addDiagonal(model_.lumpedMass, massFactor);
    for (const PointMass& p : pointMasses_) {
        const Mat3 dd = p.mass / (h * h) * p.direction * p.direction.transpose();
        Mat12 block;
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) block.block<3, 3>(3 * a, 3 * b) = p.weights[a] * p.weights[b] * dd;
        A_.addElementMatrix(p.nodes, block);
    }
}

void ImplicitEuler::calcInternalForce(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    if (factoredAt_.size() == x.size() && factoredAt_ == x) f = forceAtFactor_;
    else model_.calcInternalForce(x, f);
}

void ImplicitEuler::factorAt(const Eigen::VectorXd& x, double h) {
    factoredAt_.resize(0);
    try {
        model_.assembleStiffnessAndForce(x, A_, forceAtFactor_);
        addMassAndDamping(h);
        solver_.factorize(A_);
        factoredAt_ = x;
    } catch (const NotPositiveDefiniteError& e) {
        throw NewtonError(std::string("the implicit Euler system matrix is not positive definite (") + e.what() + ")", {});
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), {});
    }
}

void ImplicitEuler::stepWithHeldFactor(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& externalForce,
                                       double h) {
    if (!solver_.isFactored()) throw std::logic_error("ImplicitEuler::stepWithHeldFactor: nothing factored yet");
    Eigen::VectorXd R = externalForce, f;
    try {
        calcInternalForce(x, f);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), {});
    }
    R += f + applyMass(v) / h;
    if (!pointMasses_.empty()) R += applyPointMasses(v) / h;
    model_.zeroFixed(R);
    const Eigen::VectorXd dx = solver_.solve(R);
    v = dx / h;
    model_.zeroFixed(v);
    x += dx;
}

void ImplicitEuler::step(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& externalForce, double h) {
    const double alpha = settings_.rayleighMass, beta = settings_.rayleighStiffness;
    const double massFactor = 1.0 / (h * h) + alpha / h;
    Eigen::VectorXd fext = externalForce;
    model_.zeroFixed(fext);
    const double scale = std::max(fext.norm(), 1.0);
    Eigen::VectorXd xNew = x, f, R, dx;
    NewtonReport report;
    try {
        for (int iteration = 1; iteration <= settings_.newtonIterations; ++iteration) {
            // R(x) = f_ext + f_int(x) - beta K (x - x_n)/h - M ((1/h^2 + alpha/h)(x - x_n) - v_n/h)
            model_.assembleStiffnessAndForce(xNew, A_, f);
            Eigen::VectorXd u = xNew - x;
            Eigen::VectorXd Ku = A_.getUpperView().selfadjointView<Eigen::Upper>() * u;
            R = fext + f - (beta / h) * Ku - applyMass(massFactor * u - v / h);
            if (!pointMasses_.empty()) R -= applyPointMasses(u / (h * h) - v / h);
            model_.zeroFixed(R);
            report.residualHistory.push_back(R.norm());
            if (iteration > 1 && R.norm() <= settings_.residualTolerance * scale) break;
            ++report.iterations;
            addMassAndDamping(h);
            solver_.factorize(A_);
            dx = solver_.solve(R);
            xNew += dx;
        }
    } catch (const NotPositiveDefiniteError& e) {
        throw NewtonError(std::string("the implicit Euler system matrix is not positive definite (") + e.what() + ")", report);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), report);
    }
    v = (xNew - x) / h;
    model_.zeroFixed(v);
    x = xNew;
}

}  // namespace soro::fem
