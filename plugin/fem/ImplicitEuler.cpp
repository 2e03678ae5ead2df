#include "fem/ImplicitEuler.h"

#include "fem/TetForceField.h"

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

void ImplicitEuler::addMassAndDamping(double h) {
    const double massFactor = 1.0 / (h * h) + settings_.rayleighMass / h, stiffnessFactor = 1.0 + settings_.rayleighStiffness / h;
    A_.scale(stiffnessFactor);
    if (consistentMass_) A_.addScaled(massFactor, *consistentMass_);
    else A_.addDiagonal(model_.lumpedMass, massFactor);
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
