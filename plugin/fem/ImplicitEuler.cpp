#include "fem/ImplicitEuler.h"

#include "fem/Continuation.h"
#include "fem/TetForceField.h"

#include <algorithm>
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

void ImplicitEuler::addMassAndDamping(double h, double stiffnessFactor) {
    const double massFactor = 1.0 / (h * h) + settings_.rayleighMass / h;
    if (stiffnessFactor != 1.0) A_.scale(stiffnessFactor);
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

void ImplicitEuler::assembleDampingStiffness(const Eigen::VectorXd& x) {
    if (!dampsOnPositiveTangent()) return;
    if (!dampingStiffness_) dampingStiffness_ = std::make_unique<SparseAssembler>(A_);
    model_.assembleStiffness(x, 1.0, *dampingStiffness_, true);
}

double ImplicitEuler::addDampingStiffness(double h) {
    if (!dampsOnPositiveTangent()) return 1.0 + settings_.rayleighStiffness / h;
    A_.addScaled(settings_.rayleighStiffness / h, *dampingStiffness_);
    return 1.0;
}

void ImplicitEuler::calcInternalForce(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    if (factoredAt_.size() == x.size() && factoredAt_ == x) f = forceAtFactor_;
    else model_.calcInternalForce(x, f);
}

void ImplicitEuler::addFollowerForce(const Eigen::VectorXd& x, Eigen::VectorXd& R) const {
    if (!follower_.isEmpty()) follower_.addForce(x, R);
}

void ImplicitEuler::addFollowerStiffnessProduct(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& out) const {
    if (!follower_.forEachStiffnessBlock) return;
    follower_.forEachStiffnessBlock(x, [&](int a, int b, const Mat3& B) { out.segment<3>(3 * a) += B * u.segment<3>(3 * b); });
}

void ImplicitEuler::factorSystem(const Eigen::VectorXd& x, double h, double stiffnessFactor, const NewtonReport& report) {
    try {
        addMassAndDamping(h, stiffnessFactor);
        // K_f(x) on one triangle of the pattern (addNodeBlock keeps a <= b; both orders are visited).
        if (follower_.forEachStiffnessBlock) {
            followerSlots_.restart();
            follower_.forEachStiffnessBlock(x, [&](int a, int b, const Mat3& B) { followerSlots_.add(A_, a, b, B); });
        }
        try {
            solver_.factorize(A_);
        } catch (const NotPositiveDefiniteError&) {
            // The exact tangent is indefinite here (e.g. corotational elements under strong
            // compression): the step goes on with the force fields' positive approximations.
            ++positiveTangentFactorizations_;
            model_.assembleStiffness(x, 1.0, A_, true);
            addMassAndDamping(h, 1.0 + settings_.rayleighStiffness / h);
            solver_.factorize(A_);
        }
    } catch (const NotPositiveDefiniteError& e) {
        throw NewtonError(std::string("the implicit Euler system matrix is not positive definite (") + e.what() + ")", report);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), report);
    }
}

void ImplicitEuler::factorAt(const Eigen::VectorXd& x, double h) {
    factoredAt_.resize(0);
    double stiffnessFactor = 1;
    try {
        model_.assembleStiffnessAndForce(x, A_, forceAtFactor_);
        assembleDampingStiffness(x);
        stiffnessFactor = addDampingStiffness(h);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), {});
    }
    factorSystem(x, h, stiffnessFactor, {});
    factoredAt_ = x;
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
    addFollowerForce(x, R);
    model_.zeroFixed(R);
    const Eigen::VectorXd dx = solver_.solve(R);
    v = dx / h;
    model_.zeroFixed(v);
    x += dx;
}

void ImplicitEuler::step(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& externalForce, double h) {
    Eigen::VectorXd fext = externalForce;
    model_.zeroFixed(fext);
    if (settings_.newtonIterations > 1) return stepNewton(x, v, fext, h);
    // The linearized step: A(x_n) dx = R(x_n) = f_ext + f_int(x_n) + M v_n / h.
    Eigen::VectorXd f, R;
    NewtonReport report;
    double stiffnessFactor = 1;
    try {
        model_.assembleStiffnessAndForce(x, A_, f);
        assembleDampingStiffness(x);
        stiffnessFactor = addDampingStiffness(h);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), report);
    }
    R = fext + f - applyMass(-v / h);
    if (!pointMasses_.empty()) R -= applyPointMasses(-v / h);
    addFollowerForce(x, R);
    model_.zeroFixed(R);
    report.residualHistory.push_back(R.norm());
    report.iterations = 1;
    factorSystem(x, h, stiffnessFactor, report);
    const Eigen::VectorXd dx = solver_.solve(R);
    v = dx / h;
    model_.zeroFixed(v);
    x += dx;
}

// R(x) of the step and its incremental potential (ImplicitEuler.h), with K(x_n) in the damping.
class ImplicitEuler::System : public NewtonSystem {
public:
    System(ImplicitEuler& euler, const Eigen::VectorXd& x, const Eigen::VectorXd& v, const Eigen::VectorXd& fext, double h)
        : e_(euler), x_(x), fext_(fext), h_(h), massFactor_(1.0 / (h * h) + euler.settings_.rayleighMass / h),
          dampingFactor_(euler.settings_.rayleighStiffness / h), Mv_(euler.applyMass(v)) {
        if (!e_.pointMasses_.empty()) Mv_ += e_.applyPointMasses(v);
    }
    void calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& R) override {
        // R = f_ext + f_int(x) - (beta/h) K(x_n) u - M ((1/h^2 + alpha/h) u - v_n/h) - M_p (u/h^2 - v_n/h) + f_follow(x)
        e_.model_.calcInternalForce(x, R);
        const Eigen::VectorXd u = x - x_;
        R += fext_ - e_.applyMass(massFactor_ * u) + Mv_ / h_;
        if (!e_.pointMasses_.empty()) R -= e_.applyPointMasses(u / (h_ * h_));
        if (dampingFactor_ != 0) R -= dampingFactor_ * applyDampingStiffness(u);
        e_.addFollowerForce(x, R);
        e_.model_.zeroFixed(R);
    }
    bool hasPotential() const override {
        return e_.model_.hasPotential() && (e_.follower_.isEmpty() || e_.follower_.calcPotential);
    }
    double calcPotential(const Eigen::VectorXd& x, double& magnitude) override {
        // Phi = W - f_ext.x + 1/2 (1/h^2 + alpha/h) u.M u + 1/2 u.M_p u / h^2 - u.(M + M_p) v_n/h + beta/(2h) u.K(x_n) u + P_follow(x)
        const double W = e_.model_.calcStrainEnergy(x);
        const Eigen::VectorXd u = x - x_;
        double inertia = 0.5 * massFactor_ * u.dot(e_.applyMass(u));
        if (!e_.pointMasses_.empty()) inertia += 0.5 * u.dot(e_.applyPointMasses(u)) / (h_ * h_);
        const double momentum = u.dot(Mv_) / h_;
        double damping = 0;
        if (dampingFactor_ != 0) damping = 0.5 * dampingFactor_ * u.dot(applyDampingStiffness(u));
        const double follower = e_.follower_.isEmpty() ? 0.0 : e_.follower_.calcPotential(x);
        magnitude = std::abs(W) + fext_.cwiseAbs().dot(x.cwiseAbs()) + std::abs(inertia) + std::abs(momentum) + std::abs(damping) +
                    std::abs(follower);
        return W - fext_.dot(x) + inertia - momentum + damping + follower;
    }
    void factorTangent(const Eigen::VectorXd& x, int iteration) override {
        // J = (1/h^2 + alpha/h) M + K(x) + (beta/h) K(x_n) + K_f(x); at x_n that is A = ... + (1 + beta/h) K(x_n) + K_f(x_n).
        NewtonReport report;
        report.iterations = iteration;
        if (x == x_) {
            e_.A_.setZero();
            e_.A_.addScaled(1.0, *e_.startStiffness_);
            e_.factorSystem(x, h_, e_.addDampingStiffness(h_), report);
            return;
        }
        try {
            e_.model_.assembleStiffness(x, 1.0, e_.A_);
        } catch (const InvertedElementError& error) {
            throw NewtonError(std::string("implicit Euler: ") + error.what(), report);
        }
        if (dampingFactor_ != 0) e_.A_.addScaled(dampingFactor_, e_.getDampingStiffness());
        e_.factorSystem(x, h_, 1.0, report);
    }
    void solveTangent(const Eigen::VectorXd& R, Eigen::VectorXd& dx) override { dx = e_.solver_.solve(R); }
    bool applyJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& Jv) override {
        // -dR/dx v = -(df_int/dx) v + (1/h^2 + alpha/h) M v + M_p v / h^2 + (beta/h) K(x_n) v + K_f(x) v
        e_.model_.calcForceDerivative(x, v, Jv);
        Jv = e_.applyMass(massFactor_ * v) - Jv;
        if (!e_.pointMasses_.empty()) Jv += e_.applyPointMasses(v / (h_ * h_));
        if (dampingFactor_ != 0) Jv += dampingFactor_ * applyDampingStiffness(v);
        e_.addFollowerStiffnessProduct(x, v, Jv);
        e_.model_.zeroFixed(Jv);
        return true;
    }

private:
    // K_D(x_n) u, the damping's stiffness (K(x_n), or K+(x_n) with positiveDamping)
    Eigen::VectorXd applyDampingStiffness(const Eigen::VectorXd& u) const {
        Eigen::VectorXd Ku = e_.getDampingStiffness().getUpperView().selfadjointView<Eigen::Upper>() * u;
        return Ku;
    }
    ImplicitEuler& e_;
    const Eigen::VectorXd &x_, &fext_;
    double h_, massFactor_, dampingFactor_;
    Eigen::VectorXd Mv_;  // (M + M_p) v_n
};

void ImplicitEuler::stepNewton(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& fext, double h) {
    // K(x_n), for the damping of the whole step (K+(x_n) with positiveDamping) and the first tangent.
    if (!startStiffness_) startStiffness_ = std::make_unique<SparseAssembler>(A_);
    try {
        model_.assembleStiffness(x, 1.0, *startStiffness_);
        assembleDampingStiffness(x);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("implicit Euler: ") + e.what(), {});
    }
    NewtonIterationSettings settings;
    settings.maxIterations = settings_.newtonIterations;
    settings.minIterations = 1;
    settings.tolerance = settings_.residualTolerance * std::max(fext.norm(), 1.0);
    System system(*this, x, v, fext, h);
    Eigen::VectorXd xNew = x;
    const NewtonIterationResult result = iterateNewton(system, xNew, settings);
    NewtonReport report;
    report.iterations = result.iterations;
    report.residualHistory = result.residualHistory;
    // Out of iterations: the last iterate is the step; a line search that fails after a first
    // accepted step keeps that iterate too (it has the smallest merit so far).
    const bool usable = result.outcome == NewtonOutcome::Converged || result.outcome == NewtonOutcome::IterationsExhausted ||
                        (result.outcome == NewtonOutcome::LineSearchFailed && result.iterations > 1);
    if (!usable)
        throw NewtonError("implicit Euler: " + result.message + " (residual history, mN: " + formatResidualHistory(result.residualHistory) + ")",
                          report);
    v = (xNew - x) / h;
    model_.zeroFixed(v);
    x = xNew;
}

}  // namespace soro::fem
