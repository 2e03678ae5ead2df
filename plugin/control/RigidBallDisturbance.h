#pragma once
// An unmodelled disturbance on the simulated robot (issue 5, the paper's "D" experiments): a rigid
// ball of mass m (kg) hanging on a taut string of length L (mm) from a point of the plant's
// PositionEffector. The observer model knows nothing about it; only the plant feels it.
//
// Design (a staggered co-simulation, the load held over each sample): the pendulum is integrated by this component, not by
// Simbody (a Simbody body whose Ball joint pivot follows the soft body would need a prescribed
// pivot motion between samples, which the soft body does not provide). At each sample k, after the
// plant's solve (phase Control):
//   1. the pivot is the plant's effector point, extrapolated over [t_k, t_k+1]:
//      p(t) = p_k + (p_k - p_k-1) (t - t_k) / T (a first-order prediction; holding p_k instead
//      lags the plant by a sample, which pumps energy into the ball's bounce on the beam); a
//      string taut at the end of the last sample is first made taut about p_k (the ball moved
//      radially onto |b - p_k| = L, its velocity kept): the extrapolation's error is not a force;
//   2. the ball (b, v: mm, mm/s) is advanced over [t_k, t_k+1] by `substeps` steps h of a
//      projected semi-implicit Euler (RATTLE-like, symplectic when undamped):
//      v += h (g - c (v - p')), b* = b + h v,
//      b' = p + L (b* - p) / |b* - p| when |b* - p| > L (else b' = b*: the string is slack),
//      v = (b' - b) / h, with c = 2 zeta sqrt(g / L) the damping of the swing relative to the
//      pivot (dampingRatio zeta: friction where the string is tied and air drag, lumped; 0 by
//      default; a free swing then decays as exp(-zeta sqrt(g/L) t));
//   3. the string's pull on the pivot, F = -m (b' - b*) / h^2 + m c (v - p') (mN = kg mm/s^2;
//      m g when the ball hangs still), averaged over the substeps, is the plant's external load over the next sample:
//      mapped to the body's DOFs with the transpose of the point's rows (barycentric weights,
//      J^T F), set with ConstraintSolverTask::setExternalLoad.
// Coupling (`coupling`). The pull on the pivot is, with n the string's direction (pivot to ball),
// v_t the ball's velocity relative to the pivot, a_p the pivot's acceleration:
//   F = m (g.n + |v_t|^2 / L) n - m n n^T a_p   (+ the damping's reaction).
// explicit: F as computed in 3., which holds the pivot's acceleration of the last sample,
//   a_lag = (p'_k - p'_k-1) / T, so the ball's inertia reaches the plant a sample late: the
//   added-mass instability of staggered co-simulation; stable only while the ball is lighter
//   than the plant's effective mass at the effector (on the 10 g control beam a 2 g ball
//   settles, a 6 g one oscillates sample to sample), and the plant needs damping (Rayleigh);
//   on a quasi-static plant the ball bounces on the beam for ever.
// implicit (default): the ball's mass along the vertical d (gravity's direction, the string's
//   when the ball hangs) moves with the pivot inside the plant's implicit step (a fem::PointMass
//   m d d^T at the point, ConstraintSolverTask::setPointMasses), and the load is the rest,
//   F + m d d^T a_lag: the lagged inertia left is m (d d^T - n n^T) a_lag, of the order of
//   m sin^2 of the swing angle. Only while the string stays taut over a sample (a slack one
//   carries nothing; the point mass is then removed until it is taut again). Needs a dynamic plant (EulerImplicitSolver) and an effector point
//   mapped into it (BarycentricMapping).
// The string is inextensible and pulls only when taut (it goes slack, e.g. when the pivot drops
// faster than the ball falls). The ball's position and velocity, the load and the
// last pivot are Simbody discrete state (a copied State restores them).
// The ball starts at rest at angle `initialAngle` from the vertical (the direction of gravity),
// displaced along `swingDirection` (made perpendicular to gravity). Needs gravity.
//
//   <RigidBallDisturbance name="ball" effector="@Tip/tip" mass="0.0005" length="50" initialAngle="10"/>
// Throws SceneError (at the attribute) for mass or length <= 0, a point index out of range, an
// effector no ConstraintSolver drives, no gravity, a swingDirection along gravity.
#include "constraint/PositionEffector.h"
#include "core/Component.h"
#include "fem/ImplicitEuler.h"

#include <memory>

namespace soro {

class ConstraintSolver;
template <class T>
class DiscreteState;

// The ball (World frame, mm, mm/s).
struct BallState {
    Vec3 position = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    Vec3 pivotForce = Vec3::Zero();  // mN, the load held on the plant over the current sample
    Vec3 pivot = Vec3::Zero();       // mm, the pivot at the last sample
    Vec3 pivotVelocity = Vec3::Zero();  // mm/s, (p_k - p_k-1) / T of the last sample
    bool taut = true;                   // the string pulled in the last substep
};
std::ostream& operator<<(std::ostream& out, const BallState& s);

// One step h (s) of the pendulum of mass m (kg), length L (mm), pivot p (mm) moving at
// pivotVelocity (mm/s), gravity g (mm/s^2), damping c (1/s) (step 2 above); returns the string's
// pull on the pivot over the step (mN); *taut (when given): whether the string pulled.
Vec3 stepBall(BallState& ball, const Vec3& pivot, double mass, double length, const Vec3& gravity, double h,
              const Vec3& pivotVelocity = Vec3::Zero(), double damping = 0, bool* taut = nullptr);

class RigidBallDisturbance : public Component {
public:
    Link<PositionEffector> effector{this, "effector", "PositionEffector", "The plant's effector the string hangs from",
                                    Check().required()};
    Attr<int> point{this, "point", 0, "", "Which of the effector's points is the pivot (0-based, among its selected points)",
                    Check().atLeast(0)};
    Attr<double> mass{this, "mass", 0.05, "kg", "Mass of the ball", Check().positive()};
    Attr<double> length{this, "length", 50.0, "mm", "Length of the string (pivot to the ball's center)", Check().positive()};
    Attr<double> initialAngle{this, "initialAngle", 0.0, "deg", "Initial swing: angle of the string from the vertical, ball at rest",
                              Check().range(-179, 179)};
    Attr<Vec3> swingDirection{this, "swingDirection", Vec3::UnitX(), "", "Direction of the initial swing (its part perpendicular to gravity)"};
    Attr<double> dampingRatio{this, "dampingRatio", 0.0, "",
                              "Damping of the swing relative to the pivot, as a fraction of critical (string friction "
                              "and air drag, lumped): a free swing decays as exp(-dampingRatio sqrt(g/L) t)",
                              Check().range(0, 1)};
    Attr<int> substeps{this, "substeps", 50, "", "Pendulum steps per sample", Check().atLeast(1)};
    Attr<std::string> coupling{this, "coupling", "implicit", "",
                               "How the ball's inertia reaches the plant: implicit (its mass along the vertical moves with the "
                               "pivot in the plant's implicit step, the rest of the pull a sample late) or explicit (all of the "
                               "pull a sample late: only for a ball well lighter than the plant's effective mass at the point)",
                               Check().oneOf({"implicit", "explicit"})};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;

    const ConstraintSolver& getSolver() const { return *solver_; }
    const PositionEffector& getEffector() const { return *effector_; }
    const BallState& getState(const SimTK::State& state) const;
    BallState& updState(SimTK::State& state) const;
    // The pivot (the effector point) at body positions x (mm).
    Vec3 calcPivot(const Eigen::VectorXd& x) const;
    // J^T f: a force f (mN) on the pivot as a nodal load on the body's DOFs (3n).
    Eigen::VectorXd calcNodalLoad(const Vec3& f) const;
    bool isImplicit() const { return implicit_; }  // coupling, parsed at init
    // coupling="implicit": the ball's mass along the vertical at the pivot, for the plant's step.
    fem::PointMass makePointMass() const;
    Vec3 getGravity() const { return gravity_; }

private:
    const ConstraintSolver* solver_ = nullptr;
    const PositionEffector* effector_ = nullptr;
    Vec3 gravity_ = Vec3::Zero();
    const DiscreteState<BallState>* variable_ = nullptr;
    bool implicit_ = true;
};

}  // namespace soro
