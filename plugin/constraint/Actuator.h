#pragma once
// What the ConstraintSolver needs from an actuator, whatever it is: a cable (CableBase: lambda a
// tension in mN, delta_a a shortening in mm) or a pressurized cavity (SurfacePressureConstraint:
// lambda a pressure in kPa, delta_a a volume growth in mm^3). Each actuator is one scalar
// constraint delta_a(x) on the points of its node (ConstraintPoints) with
//   H = d delta_a / dx   (its row, 1 x 3n, mapped to the body's DOFs: the force on the body is H^T lambda),
//   lambda d2(delta_a)/dx2  (the derivative of that force: its stiffness is -lambda d2 delta_a/dx2,
//                            the cable's geometric stiffness, the pressure's follower-load stiffness),
// and the limits and commands of fem/Actuation.h in its own units.
#include "constraint/ConstraintPoints.h"
#include "fem/Actuation.h"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace soro {

// What an actuator is asked to do at a sample (Displacement, Force or HoldForce; fem/Actuation.h).
using ActuatorCommand = fem::ActuatorCommand;

class Actuator : public Component {
public:
    // The units of lambda, delta_a and the measured quantity (length or volume), for outputs and
    // messages: {"mN", "mm", "mm"} for a cable, {"kPa", "mm3", "mm3"} for a cavity.
    struct Units {
        const char* force;
        const char* displacement;
        const char* measure;
    };
    virtual Units getUnits() const = 0;

    const ConstraintPoints& getPoints() const { return points_; }
    // The points of its point set it acts on (indices into getPoints()).
    const std::vector<int>& getSelectedPoints() const { return selected_; }
    // delta_a(x) for body positions x (3n): the shortening L0 - L(x), the volume growth V(x) - V0.
    virtual double calcDisplacement(const Eigen::VectorXd& x) const = 0;
    // The measured quantity at x: the cable's length L (mm), the cavity's volume V (mm^3).
    virtual double calcMeasure(const Eigen::VectorXd& x) const = 0;
    // d delta_a / dp_k on the selected points (3k, point k of getSelectedPoints() at 3k).
    virtual Eigen::VectorXd calcPointRow(const Eigen::VectorXd& x) const = 0;
    // row (1 x 3n) += H = d delta_a / dx at x (calcPointRow mapped to the body).
    void addRow(const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> row) const;
    // The stiffness -lambda d2 delta_a/dx2 = J^T G J in factored form, J (rows x 3n), G (rows x
    // rows, symmetric), rows = getGeometricStiffnessRows().
    virtual int getGeometricStiffnessRows() const = 0;
    virtual void calcGeometricStiffness(const Eigen::VectorXd& x, double lambda, Eigen::Ref<Eigen::MatrixXd> J,
                                        Eigen::Ref<Eigen::MatrixXd> G) const = 0;
    // Actuators whose stiffness is sparse on the body (a cavity: 3x3 blocks between the nodes
    // around neighbouring surface points, too many for the factored form) put it into the body's
    // factored operator in quasi-static solves (ConstraintStep::linearize) instead: true for those.
    virtual bool hasSparseStiffness() const { return false; }
    // add(u, v, B) for each 3x3 term B of -lambda d2 delta_a/dx2 at the body nodes (u, v) (both
    // (u, v) and (v, u); several terms per pair add up). Only where hasSparseStiffness().
    virtual void forEachStiffnessBlock(const Eigen::VectorXd& /*x*/, double /*lambda*/,
                                       const std::function<void(int, int, const Eigen::Matrix3d&)>& /*add*/) const {}
    // A geometric degeneracy at x that explains a failure (a collapsed cable segment), described, or "".
    virtual std::string describeCollapsedSegment(const Eigen::VectorXd&, double) const { return ""; }
    // Its limits for the actuation problem (fem/Actuation.h), and the command at the start of a run.
    virtual fem::ActuatorLimits getLimits() const = 0;
    virtual ActuatorCommand getInitialCommand() const = 0;

protected:
    // Binds the actuator to the point set of its node (checks one ConstraintSolver acts on it);
    // the subclass then selects its points in selected_.
    void bindPoints(Scene& scene);
    // J rows (3 per selected point) mapping the body DOFs to the selected points.
    void calcPointMap(Eigen::Ref<Eigen::MatrixXd> J) const;

    ConstraintPoints points_;
    std::vector<int> selected_;
};

}  // namespace soro
