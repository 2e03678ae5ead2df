#pragma once
// The cable model shared by CableConstraint (direct actuation) and CableActuator (driven by a
// controller), as SoftRobots shares one cable geometry between its cable components.
//
// The cable runs through points of its node's point set (ConstraintPoints), ordered from the
// pulled end to the anchored end, from a fixed World `pullPoint` (or, with hasPullPoint="false",
// from its first point). Via points slide without friction:
//   L(x) = |pullPoint - p_0| + sum_i |p_{i+1} - p_i|,   delta_a = L0 - L(x)  (shortening, mm),
//   H = -dL/dx (one row on the body DOFs, through the mapping),  lambda = tension (mN).
// Limits: minForce <= lambda <= maxForce (minForce = 0 by default: a cable cannot push; SOFA's
// cables are two-sided, give minForce="-1e9" to reproduce SOFA scenes whose idle cables hold their
// length), -maxNegativeDisp <= delta_a <= maxPositiveDisp, |delta_a(k) - delta_a(k-1)| <=
// maxDispVariation per sample. Omitted limits are infinite.
#include "constraint/Actuator.h"
#include "fem/CableGeometry.h"

#include <limits>
#include <memory>

namespace soro {

class CableBase : public Actuator {
public:
    static constexpr double kNoLimit = std::numeric_limits<double>::infinity();

    Attr<std::vector<int>> indices{this, "indices", {}, "", "Cable points, from the pulled end to the anchored end (default: all, in order)"};
    Attr<Vec3> pullPoint{this, "pullPoint", Vec3::Zero(), "mm", "Fixed World point the cable is pulled from (required unless hasPullPoint=\"false\")"};
    Attr<bool> hasPullPoint{this, "hasPullPoint", true, "", "false: the first point is the pulled end"};
    Attr<double> minForce{this, "minForce", 0.0, "mN", "Smallest tension (0: the cable cannot push; e.g. -1e9 for a two-sided SOFA cable)"};
    Attr<double> maxForce{this, "maxForce", kNoLimit, "mN", "Largest tension (default: no limit)"};
    Attr<double> maxPositiveDisp{this, "maxPositiveDisp", kNoLimit, "mm", "Largest shortening delta_a (default: no limit)", Check().nonNegative()};
    Attr<double> maxNegativeDisp{this, "maxNegativeDisp", kNoLimit, "mm", "Largest lengthening -delta_a (default: no limit)", Check().nonNegative()};
    Attr<double> maxDispVariation{this, "maxDispVariation", kNoLimit, "mm", "Largest change of delta_a per sample (default: no limit)",
                                  Check().nonNegative()};

    void init(Scene& scene) override;
    Units getUnits() const override { return {"mN", "mm", "mm"}; }
    double getRestLength() const { return restLength_; }  // L0, mm
    // calcLength, calcPointRow and calcGeometricStiffness throw std::runtime_error "CableConstraint
    // 'north': zero-length cable segment: points 0 and 1 of MechanicalObject 'points' coincide (at
    // ...)" when two consecutive cable points, or the pull point and the first one, coincide at x.
    // L(x) for body positions x (3n); delta_a(x) = L0 - L(x).
    double calcLength(const Eigen::VectorXd& x) const;
    double calcMeasure(const Eigen::VectorXd& x) const override { return calcLength(x); }
    double calcDisplacement(const Eigen::VectorXd& x) const override { return restLength_ - calcLength(x); }
    // H on the cable's points: -dL/dp_k.
    Eigen::VectorXd calcPointRow(const Eigen::VectorXd& x) const override;
    // The cable's geometric stiffness lambda d2L/dx2 = J^T G J: J (3k x 3n) maps the body DOFs to
    // the k cable points, G = lambda d2L/dp2 (3k x 3k).
    int getGeometricStiffnessRows() const override { return 3 * getCablePointCount(); }
    void calcGeometricStiffness(const Eigen::VectorXd& x, double tension, Eigen::Ref<Eigen::MatrixXd> J,
                                Eigen::Ref<Eigen::MatrixXd> G) const override;
    int getCablePointCount() const { return static_cast<int>(selected_.size()); }
    // The first segment shorter than `fraction` of its rest length at x, described ("points 3 and 4
    // of MechanicalObject 'points' are 0.04 mm apart, 6 mm at rest"), or "" when none is. A segment
    // that short is material between two via points compressed almost to nothing along the cable:
    // the tension pulls the points through each other, where the segment's direction and so the
    // cable's force flip (the SoftRobots Trunk's short cables pulled 30 mm).
    std::string describeCollapsedSegment(const Eigen::VectorXd& x, double fraction) const override;
    // The limits above for the actuation problem (fem/Actuation.h).
    fem::ActuatorLimits getLimits() const override {
        return {minForce.get(), maxForce.get(), -maxNegativeDisp.get(), maxPositiveDisp.get(), maxDispVariation.get()};
    }

private:
    struct Segment {
        bool fromPullPoint;  // the segment pull point -> first point
        std::string text;    // "points 1 and 2 of MechanicalObject 'points' coincide (at 50 5 9 mm)"
    };
    void cablePoints(const Eigen::VectorXd& x, std::vector<Vec3>& out) const;
    // The shortest segment of the cable through the points p, described in scene terms.
    Segment findShortestSegment(const std::vector<Vec3>& p) const;
    // Throws the runtime error of a zero-length segment among the points p.
    [[noreturn]] void throwZeroLengthSegment(const std::vector<Vec3>& p) const;

    std::unique_ptr<fem::CableGeometry> geometry_;
    double restLength_ = 0;
    std::vector<double> restSegments_;  // segment lengths at rest, in cable order (the pull segment first, if any)
};

}  // namespace soro
