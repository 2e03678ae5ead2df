#pragma once
// Backward Euler for a soft body with Rayleigh damping (numerics layer, EulerImplicitSolver in
// scenes). One step of size h from (x_n, v_n):
//   M (v - v_n)/h = f_ext + f_int(x) - D v,   x = x_n + h v,   D = alpha M + beta K(x_n)
// solved for x by Newton on
//   R(x) = f_ext + f_int(x) - D (x - x_n)/h - M ((x - x_n)/h - v_n)/h = 0,
//   A dx = R,  A = M/h^2 + D/h + K = (1/h^2 + alpha/h) M + (1 + beta/h) K.
// newtonIterations = 1 is the classic linearized implicit Euler (SOFA's EulerImplicitSolver): one
// solve A(x_n) dx = R(x_n), x = x_n + dx. More iterations run the globalized Newton of
// fem/Continuation.h on R (at least one iteration; converged when ||R|| <= residualTolerance *
// max(||f_ext||, 1 mN)), with the damping stiffness frozen at the start of the step,
//   D = alpha M + beta K(x_n),  R(x) = f_ext + f_int(x) - D (x - x_n)/h - M ((x - x_n)/h - v_n)/h,
//   J(x) = -dR/dx = (1/h^2 + alpha/h) M + K(x) + (beta/h) K(x_n)   (= A at x = x_n),
// and a line search on the incremental potential where the model has one (its gradient is -R):
//   Phi(x) = Pi(x) + 1/2 (1/h^2 + alpha/h) u.M u - u.M v_n/h + beta/(2h) u.K(x_n) u,  u = x - x_n,
// else the natural monotonicity test (fem/Continuation.h). When the iteration budget runs out the last iterate is the step (a fixed number
// of iterations, as before); a line search that finds no step at the first iteration, an undefined
// element or a non-finite residual is a NewtonError.
// Where A (or J) is not positive definite, it is factored with the force fields' positive
// tangent (addPositiveStiffness) in place of K(x): (1/h^2 + alpha/h) M + (1 + beta/h) K+(x);
// getPositiveTangentFactorizations() counts those. Still not positive definite (a free node
// without mass or stiffness): NewtonError.
// positiveDamping: the damping's stiffness is the force fields' positive tangent K+(x_n) (R K0 R^T
// for the corotational fields), D = alpha M + beta K+(x_n), in A, J, R and Phi in place of K(x_n).
// The exact tangent of formulation="energy" is indefinite under compression (its stress terms),
// and v.D v < 0 there puts energy into the body at every step: the paper plant's sway
// (docs/solvers.md, "Damping on the exact tangent").
// A follower load (setFollowerLoad: a cavity's pressure) adds its f(x) to R at the configuration of
// each residual and its stiffness K_f(x) = -df/dx to A (or J) at that of each factorization.
// Fixed DOFs keep x and have v = 0.
#include "fem/CholmodSolver.h"
#include "fem/SoftBodyModel.h"
#include "fem/StaticNewton.h"

#include <functional>

namespace soro::fem {

// A mass m that moves with a point of the body in one direction d only: the inertia along a taut
// string of a ball hanging from the point (control/RigidBallDisturbance.h, implicit coupling).
// The point is p = sum_a w_a x_{n_a} (a barycentric embedding), so the mass adds
//   M_p = m (w w^T) (x) (d d^T)   (12 x 12, on the 4 nodes)
// to M in the step's inertia: A += M_p / h^2 and R -= M_p ((x - x_n)/h^2 - v_n/h) (no Rayleigh
// damping on it). The energy of calcTotalEnergy leaves it out.
struct PointMass {
    Tet nodes{};
    Eigen::Vector4d weights = Eigen::Vector4d::Zero();
    Vec3 direction = Vec3::UnitZ();  // unit
    double mass = 0;                 // kg
};

// A load that follows the body within a step: a cavity's pressure p, held over the step, pushes
// with p dV/dx(x) at the configuration x the step reaches, not at x_n (SurfacePressureConstraint in
// dynamic solves). Its force f(x) goes into every residual of the step, and its stiffness
// K_f = -df/dx into every operator, A += K_f(x) (no Rayleigh damping on it), so that the linearized
// step is its first-order expansion and the Newton iterations keep converging quadratically. A
// load whose stiffness is left out (forEachStiffnessBlock empty) is still followed, with a
// tangent that misses it.
struct FollowerLoad {
    // f += f(x) (3n, mN).
    std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& f)> addForce;
    // add(a, b, B) for each 3x3 term B of K_f(x) between nodes a and b (both (a, b) and (b, a);
    // several terms per pair add up), on node pairs of the model's pattern (SoftBodyModel::couplings).
    std::function<void(const Eigen::VectorXd& x, const std::function<void(int, int, const Mat3&)>& add)> forEachStiffnessBlock;
    // Its potential P(x) with f = -dP/dx (a pressure: -p V(x)) for the line search on the
    // incremental potential; empty: the load is not conservative and the step uses the natural
    // monotonicity test.
    std::function<double(const Eigen::VectorXd& x)> calcPotential;
    bool isEmpty() const { return !addForce; }
};

struct ImplicitEulerSettings {
    double rayleighMass = 0.0;       // alpha, 1/s
    double rayleighStiffness = 0.0;  // beta, s
    int newtonIterations = 1;
    bool positiveDamping = false;    // beta K+(x_n) in D instead of beta K(x_n)
    double residualTolerance = 1e-10;
};

class ImplicitEuler {
public:
    // Throws std::invalid_argument if the model has no mass.
    ImplicitEuler(const SoftBodyModel& model, ImplicitEulerSettings settings);
    // Advances x, v (3n each) by h (s). Throws NewtonError (x, v unchanged) if A has no positive
    // definite approximation or an element becomes undefined (see above).
    void step(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& externalForce, double h);
    // M v (kg.mm/s) with the body's mass (lumped or consistent), fixed DOFs zeroed.
    Eigen::VectorXd applyMass(const Eigen::VectorXd& v) const;
    // 1/2 v.M v + W(x) - f_ext.x
    double calcTotalEnergy(const Eigen::VectorXd& x, const Eigen::VectorXd& v, const Eigen::VectorXd& externalForce) const;
    // Factor A = (1/h^2 + alpha/h) M + (1 + beta/h) K(x) (for compliance at a given configuration).
    // f_int(x) is computed in the same pass over the elements and kept for a step from this x.
    void factorAt(const Eigen::VectorXd& x, double h);
    // One linearized step with the factor held now (factorAt or an earlier step), which may be of
    // A at an earlier configuration (factor reuse): x += dx, v = dx / h with
    //   A_held dx = R(x_n) = f_ext + f_int(x_n) + M v_n / h.
    // With the factor of A(x_n) this is the step of newtonIterations = 1. Throws NewtonError if an
    // element is undefined at x_n, std::logic_error if nothing was factored.
    void stepWithHeldFactor(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& externalForce, double h);
    // Point masses added to M from the next step or factorAt on (replacing earlier ones).
    // Throws std::invalid_argument for a node out of range, a fixed DOF among the nodes', a mass
    // < 0 or a direction that is not a unit vector.
    void setPointMasses(std::vector<PointMass> masses);
    // The follower load of the next steps and factorizations (replacing an earlier one; an empty
    // one removes it).
    void setFollowerLoad(FollowerLoad load) { follower_ = std::move(load); }
    // The factor of the last A (by step or factorAt).
    CholmodSolver& updFactor() { return solver_; }
    SparseAssembler& updMatrix() { return A_; }
    // Factorizations that fell back to the positive tangent approximation (the exact A was indefinite).
    int getPositiveTangentFactorizations() const { return positiveTangentFactorizations_; }

private:
    class System;
    // A_ = (1/h^2 + alpha/h) M + stiffnessFactor S (+ the point masses / h^2), S already in A_.
    void addMassAndDamping(double h, double stiffnessFactor);
    // Adds the mass and damping to A_ (as above) and the follower load's stiffness K_f(x), and
    // factors it; where that is not positive definite, factors (1/h^2 + alpha/h) M + (1 + beta/h)
    // K+(x) instead (without K_f). Throws NewtonError.
    void factorSystem(const Eigen::VectorXd& x, double h, double stiffnessFactor, const NewtonReport& report);
    // positiveDamping with a stiffness damping: the damping's stiffness is K+, kept apart.
    bool dampsOnPositiveTangent() const { return settings_.positiveDamping && settings_.rayleighStiffness != 0; }
    // dampingStiffness_ = K+(x) (where dampsOnPositiveTangent).
    void assembleDampingStiffness(const Eigen::VectorXd& x);
    // With A_ = K: adds (beta/h) K+ (dampingStiffness_, assembled) where dampsOnPositiveTangent and
    // returns the stiffness factor left for addMassAndDamping, 1; else returns 1 + beta/h (the
    // damping on K itself).
    double addDampingStiffness(double h);
    // The damping's stiffness at x_n of the Newton step: K+(x_n) or K(x_n).
    const SparseAssembler& getDampingStiffness() const { return dampsOnPositiveTangent() ? *dampingStiffness_ : *startStiffness_; }
    // The globalized Newton step (newtonIterations > 1).
    void stepNewton(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& fext, double h);
    // sum over the point masses of M_p u (3n).
    Eigen::VectorXd applyPointMasses(const Eigen::VectorXd& u) const;
    // f_int(x): the one kept by factorAt when x is its configuration, computed otherwise.
    void calcInternalForce(const Eigen::VectorXd& x, Eigen::VectorXd& f) const;
    // R += the follower load's force at x; out += K_f(x) u.
    void addFollowerForce(const Eigen::VectorXd& x, Eigen::VectorXd& R) const;
    void addFollowerStiffnessProduct(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& out) const;

    const SoftBodyModel& model_;
    ImplicitEulerSettings settings_;
    SparseAssembler A_;
    std::unique_ptr<SparseAssembler> consistentMass_;  // when the mass is consistent
    CholmodSolver solver_;
    Eigen::VectorXd factoredAt_, forceAtFactor_;  // x of the last factorAt and f_int(x) there
    std::vector<PointMass> pointMasses_;
    FollowerLoad follower_;
    NodeBlockCache followerSlots_;  // where K_f's blocks go in A_
    std::unique_ptr<SparseAssembler> startStiffness_;  // K(x_n) of the Newton step (its damping)
    std::unique_ptr<SparseAssembler> dampingStiffness_;  // K+(x_n) with positiveDamping
    int positiveTangentFactorizations_ = 0;
};

}  // namespace soro::fem
