#include "control/RigidBallDisturbance.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "core/DiscreteState.h"
#include "core/Sample.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "solver/SoftBodySolver.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace soro {

std::ostream& operator<<(std::ostream& out, const BallState& s) {
    return out << "ball at " << s.position.transpose() << " mm, velocity " << s.velocity.transpose() << " mm/s, pull "
               << s.pivotForce.transpose() << " mN, pivot at " << s.pivot.transpose() << " mm";
}

Vec3 stepBall(BallState& ball, const Vec3& pivot, double mass, double length, const Vec3& gravity, double h,
              const Vec3& pivotVelocity, double damping) {
    // Unconstrained semi-implicit step under gravity and the damping relative to the pivot.
    const Vec3 dampingAcceleration = -damping * (ball.velocity - pivotVelocity);
    const Vec3 velocity = ball.velocity + h * (gravity + dampingAcceleration);
    const Vec3 free = ball.position + h * velocity;
    // A taut string: project back onto the sphere of radius L around the pivot. A slack one
    // (the ball inside the sphere) pulls nothing.
    const Vec3 r = free - pivot;
    const double distance = r.norm();
    const Vec3 projected = distance > length ? Vec3(pivot + length * r / distance) : free;
    // The velocity consistent with the projected motion; the string's impulse gives its force.
    ball.velocity = (projected - ball.position) / h;
    ball.position = projected;
    // The string's pull, and the reaction of the damping where the string is tied.
    return -mass * (projected - free) / (h * h) - mass * dampingAcceleration;
}

namespace {

// The per-run side: the plant's task, found at the first sample.
class BallTask final : public SampleTask {
public:
    BallTask(const RigidBallDisturbance& component, const RunContext& context, double dt)
        : component_(component), context_(context), dt_(dt) {}
    Phase getPhase() const override { return Phase::Control; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (!task_) {
            task_ = dynamic_cast<ConstraintSolverTask*>(context_.findTask(component_.getSolver()));
            if (!task_) throw std::runtime_error(component_.describe() + ": " + component_.getSolver().describe() + " has no task in this run");
        }
        // The pivot at t_k.
        const Vec3 pivot = component_.calcPivot(component_.getSolver().getSolver().getBody().getState(state).x);
        BallState& ball = component_.updState(state);
        const double mass = component_.mass.get(), length = component_.length.get();
        const Vec3 g = component_.getGravity();
        if (sample.index == 0) {
            // At rest, initialAngle from the vertical toward swingDirection.
            const Vec3 down = g.normalized();
            Vec3 side = component_.swingDirection.get() - component_.swingDirection.get().dot(down) * down;
            const double angle = component_.initialAngle.get() * M_PI / 180.0;
            ball.position = pivot + length * (std::cos(angle) * down + std::sin(angle) * side.normalized());
            ball.velocity.setZero();
            ball.pivot = pivot;
        }
        // Its velocity over the last sample, (p_k - p_k-1) / dt.
        const Vec3 pivotVelocity = (pivot - ball.pivot) / dt_;
        ball.pivot = pivot;
        // Substeps over [t_k, t_k+1], the pivot moving on at its velocity at t_k; the mean pull is the plant's load over the next sample.
        const int n = component_.substeps.get();
        const double h = dt_ / n;
        Vec3 pull = Vec3::Zero();
        const double damping = 2 * component_.dampingRatio.get() * std::sqrt(g.norm() / length);
        for (int s = 0; s < n; ++s) pull += stepBall(ball, pivot + (s + 1) * h * pivotVelocity, mass, length, g, h, pivotVelocity, damping);
        ball.pivotForce = pull / n;
        task_->setExternalLoad(component_.calcNodalLoad(ball.pivotForce));
    }

private:
    const RigidBallDisturbance& component_;
    const RunContext& context_;
    double dt_;
    ConstraintSolverTask* task_ = nullptr;
};

}  // namespace

void RigidBallDisturbance::init(Scene& scene) {
    effector_ = effector.get();
    if (!effector_) fail(effector, "expected a link to the plant's PositionEffector");
    scene.requireInitialized(*effector.get());
    if (point.get() >= static_cast<int>(effector_->getSelectedPoints().size()))
        fail(point, "expected the index of one of the " + std::to_string(effector_->getSelectedPoints().size()) + " points of " +
                        effector_->describe() + ", got " + std::to_string(point.get()));
    gravity_ = getNode()->getGravity();
    if (!(gravity_.norm() > 0)) fail("the ball needs gravity (the node's gravity is zero)");
    if (initialAngle.get() != 0 && !((swingDirection.get() - swingDirection.get().dot(gravity_.normalized()) * gravity_.normalized()).norm() > 1e-9))
        fail(swingDirection, "is parallel to gravity: it gives no direction to swing in");
}

void RigidBallDisturbance::addToSystem(SystemBuilder& builder) {
    // The ConstraintSolver that acts on the effector drives the plant and takes the load.
    for (const auto& c : effector_->getPoints().getBody().getNode()->getComponents())
        if (auto* s = dynamic_cast<const ConstraintSolver*>(c.get())) solver_ = s;
    if (!solver_ || std::find(solver_->getEffectors().begin(), solver_->getEffectors().end(), effector_) == solver_->getEffectors().end())
        fail(effector, effector_->describe() + " is not driven by a ConstraintSolver of its soft body's node");
    variable_ = DiscreteState<BallState>::add(builder, BallState{});
}

std::unique_ptr<SampleTask> RigidBallDisturbance::makeSampleTask(const RunContext& context) const {
    return std::make_unique<BallTask>(*this, context, getNode()->getDt());
}

const BallState& RigidBallDisturbance::getState(const SimTK::State& state) const { return variable_->get(state); }
BallState& RigidBallDisturbance::updState(SimTK::State& state) const { return variable_->upd(state); }

Vec3 RigidBallDisturbance::calcPivot(const Eigen::VectorXd& x) const {
    std::vector<Vec3> positions;
    effector_->getPoints().calcPositions(x, positions);
    return positions.at(static_cast<size_t>(effector_->getSelectedPoints()[static_cast<size_t>(point.get())]));
}

Eigen::VectorXd RigidBallDisturbance::calcNodalLoad(const Vec3& f) const {
    // The rows of the pivot's three coordinates, mapped to the body (J), then J^T f.
    const ConstraintPoints& points = effector_->getPoints();
    const int j = effector_->getSelectedPoints()[static_cast<size_t>(point.get())];
    Eigen::MatrixXd onPoints = Eigen::MatrixXd::Zero(3, 3 * points.size());
    onPoints.middleCols<3>(3 * j).setIdentity();
    Eigen::MatrixXd onBody = Eigen::MatrixXd::Zero(3, 3 * points.getBody().getNodeCount());
    points.addRowsToBody(onPoints, onBody);
    return onBody.transpose() * f;
}

}  // namespace soro
