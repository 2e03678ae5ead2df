#include "control/RigidBallDisturbance.h"

#include "constraint/BarycentricMapping.h"
#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "core/DiscreteState.h"
#include "core/Sample.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "solver/EulerImplicitSolver.h"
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
              const Vec3& pivotVelocity, double damping, bool* taut) {
    // Unconstrained semi-implicit step under gravity and the damping relative to the pivot.
    const Vec3 dampingAcceleration = -damping * (ball.velocity - pivotVelocity);
    const Vec3 velocity = ball.velocity + h * (gravity + dampingAcceleration);
    const Vec3 free = ball.position + h * velocity;
    // A taut string: project back onto the sphere of radius L around the pivot. A slack one
    // (the ball inside the sphere) pulls nothing.
    const Vec3 r = free - pivot;
    const double distance = r.norm();
    const Vec3 projected = distance > length ? Vec3(pivot + length * r / distance) : free;
    if (taut) *taut = distance > length;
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
            ball.pivotVelocity.setZero();
            ball.taut = true;
        }
        // Its velocity over the last sample, (p_k - p_k-1) / dt, and the change since the last
        // one: the pivot's acceleration a_lag that the pull below holds (the ball's inertia).
        const Vec3 pivotVelocity = (pivot - ball.pivot) / dt_;
        const Vec3 lagAcceleration = (pivotVelocity - ball.pivotVelocity) / dt_;
        ball.pivot = pivot;
        ball.pivotVelocity = pivotVelocity;
        // A string taut at the end of the last sample is taut about the pivot where it really is,
        // not where the extrapolation put it: the ball is moved onto that sphere, its velocity
        // kept (a position projection, no force). Projecting it in the first substep instead
        // turned the extrapolation's error, (p_k+1 - 2 p_k + p_k-1), into a velocity kick
        // `substeps` times the pivot's change of velocity, which flung the ball slack.
        if (ball.taut && sample.index > 0) {
            const Vec3 r = ball.position - pivot;
            if (r.norm() > 0) ball.position = pivot + length * r.normalized();
        }
        // Substeps over [t_k, t_k+1], the pivot moving on at its velocity at t_k; the mean pull is the plant's load over the next sample.
        const int n = component_.substeps.get();
        const double h = dt_ / n;
        Vec3 pull = Vec3::Zero();
        const double damping = 2 * component_.dampingRatio.get() * std::sqrt(g.norm() / length);
        int tautSteps = 0;
        for (int s = 0; s < n; ++s) {
            bool taut = false;
            pull += stepBall(ball, pivot + (s + 1) * h * pivotVelocity, mass, length, g, h, pivotVelocity, damping, &taut);
            tautSteps += taut;
            ball.taut = taut;
        }
        ball.pivotForce = pull / n;
        // Implicit coupling, while the string stays taut over the sample (a slack string carries
        // no inertia): the vertical part of the ball's inertia is the plant's point mass over the
        // next sample (it moves with the pivot in the plant's step), so the load leaves it out:
        // + m d d^T a_lag.
        const bool carried = component_.isImplicit() && tautSteps == n;
        if (carried != pointMassSet_) {
            task_->setPointMasses(carried ? std::vector<fem::PointMass>{component_.makePointMass()} : std::vector<fem::PointMass>{});
            pointMassSet_ = carried;
        }
        Vec3 load = ball.pivotForce;
        if (carried) {
            const Vec3 d = g.normalized();
            load += mass * d * d.dot(lagAcceleration);
        }
        task_->setExternalLoad(component_.calcNodalLoad(load));
    }

private:
    const RigidBallDisturbance& component_;
    const RunContext& context_;
    double dt_;
    ConstraintSolverTask* task_ = nullptr;
    bool pointMassSet_ = false;  // whether the plant's task holds the ball's point mass
};

}  // namespace

void RigidBallDisturbance::init(Scene& scene) {
    implicit_ = coupling.get() == "implicit";
    effector_ = effector.get();
    if (!effector_) fail(effector, "expected a link to the plant's PositionEffector");
    scene.requireInitialized(*effector.get());
    if (point.get() >= static_cast<int>(effector_->getSelectedPoints().size()))
        fail(point, "expected the index of one of the " + std::to_string(effector_->getSelectedPoints().size()) + " points of " +
                        effector_->describe() + ", got " + std::to_string(point.get()));
    if (isImplicit() && !effector_->getPoints().getMapping())
        fail(coupling, "\"implicit\" needs the effector's points mapped into the plant (a BarycentricMapping in " +
                           effector_->getNode()->getPath() + "); use coupling=\"explicit\"");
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
    if (isImplicit() && !dynamic_cast<const EulerImplicitSolver*>(&solver_->getSolver()))
        fail(coupling, "\"implicit\" adds the ball's inertia to the plant's implicit step, but " + solver_->getSolver().describe() +
                           " has none (a dynamic plant: EulerImplicitSolver); use coupling=\"explicit\"");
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

fem::PointMass RigidBallDisturbance::makePointMass() const {
    const int j = effector_->getSelectedPoints()[static_cast<size_t>(point.get())];
    const fem::BarycentricEmbedding& embedding = effector_->getPoints().getMapping()->getEmbedding();
    fem::PointMass p;
    p.nodes = embedding.getTetrahedron(j);
    p.weights = embedding.getWeights(j);
    p.direction = gravity_.normalized();
    p.mass = mass.get();
    return p;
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
