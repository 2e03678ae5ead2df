#pragma once
// Common part of the soft-body solvers (StaticSolver, EulerImplicitSolver): they gather the
// components of their node by role (softbody/SoftBodyParts.h), with the force fields of the child
// nodes that have no MechanicalObject of their own (on some of the body's tetrahedra, added to the
// others: softbody/BodyForceFields.h), into one fem::SoftBodyModel, add
// gravity from the node context on the lumped masses, and advance the node's MechanicalObject at
// every sample (phase Solve, before controllers and outputs). The initial sample (k = 0) is the
// initial state; solving starts at k = 1.
#include "core/Component.h"
#include "fem/SoftBodyModel.h"
#include "solver/SoftBodyStepper.h"

#include <memory>

namespace soro {

class MechanicalObject;

class SoftBodySolver : public Component {
public:
    void init(Scene& scene) override;
    const fem::SoftBodyModel& getModel() const { return model_; }
    const MechanicalObject& getBody() const { return *body_; }
    // f_ext (3n, mN): gravity on the lumped masses plus the constant loads; fixed DOFs included.
    const Eigen::VectorXd& getExternalForce() const { return externalForce_; }
    // BLAS threads from the node's SparseLDLSolver (1 without one).
    int getBlasThreads() const { return blasThreads_; }
    // A per-run stepper for a sampling period dt.
    virtual std::unique_ptr<SoftBodyStepper> makeStepper(double dt) const = 0;
    // Without a ConstraintSolver in the node, the solver steps its body itself at every sample;
    // with one, the ConstraintSolver drives the stepper and this returns nullptr.
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
    bool isDrivenByConstraints() const { return drivenByConstraints_; }
    // Checks the state the sample's solve reached, before it goes into the Simbody State: every
    // position x and velocity v (3n) finite, and no tetrahedron inverted (det F <= 0). Throws
    // std::runtime_error naming `solvedBy` (this solver, or the ConstraintSolver driving it), the
    // body and the first bad node or element. O(n + elements): run after every sample.
    void checkSolvedState(const Eigen::VectorXd& x, const Eigen::VectorXd& v, const Component& solvedBy) const;

protected:
    MechanicalObject* body_ = nullptr;

private:
    fem::SoftBodyModel model_;
    Eigen::VectorXd externalForce_;
    int blasThreads_ = 1;
    bool drivenByConstraints_ = false;
};

}  // namespace soro
