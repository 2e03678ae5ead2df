#pragma once
// A pressurized cavity (SoftRobots' SurfacePressureConstraint): a closed triangulated surface on
// the points of its node (usually a MechanicalObject mapped into the soft body by a
// BarycentricMapping), whose enclosed volume V(x) is the actuator's constraint:
//   delta_a = V(x) - V0   (volume growth, mm^3),   lambda = the pressure p (kPa = mN/mm^2),
//   H = dV/dx            (the area-weighted normals: the pressure's nodal load is p dV/dx, mN),
//   -p d2V/dx2           (the follower-load stiffness of the pressure, in quasi-static tangents),
// with V and its derivatives from the divergence theorem (fem/CavityVolume.h). W_aa and W_ea
// then hold the cavity's rows as they hold a cable's: W_aa in mm^3/kPa, W_ea in mm/kPa.
//
// Orientation: the triangles' normals (b - a) x (c - a) point out of the air, into the material
// (counter-clockwise seen from inside the material; V0 > 0). A surface oriented the other way is a
// load-time error unless flipNormal="true" reverses it. The surface must be closed (every edge
// shared by two triangles traversing it in opposite directions): an open or inconsistently
// oriented one is a load-time error at `triangles`, unless allowOpen="true" says it is open on
// purpose (its volume is then that of the cone from the origin over the triangles: the volume of
// the cavity when its openings lie in planes through the origin, e.g. symmetry planes).
//
// valueType="pressure": the pressure is imposed (value in kPa); valueType="volumeGrowth": the
// volume growth is (value in mm^3), within the limits; controllers set either through the
// ConstraintSolver. Limits (omitted: none, as in SOFA; a cavity may be under vacuum):
// minPressure <= p <= maxPressure, minVolumeGrowth <= delta_a <= maxVolumeGrowth,
// |delta_a(k) - delta_a(k-1)| <= maxVolumeGrowthVariation per sample.
#include "constraint/Actuator.h"
#include "fem/CavityVolume.h"
#include "softbody/SoftBodyParts.h"

#include <limits>

namespace soro {

class SurfacePressureConstraint : public Actuator, public SoftStiffnessCouplings {
public:
    static constexpr double kNoLimit = std::numeric_limits<double>::infinity();

    Attr<std::vector<int>> triangles{this, "triangles", {}, "",
                                     "The cavity's triangles, 3 point indices each, normals out of the air (default: the "
                                     "triangles of the node's mesh loader or MeshTopology)"};
    Attr<std::string> valueType{this, "valueType", "pressure", "", "pressure (value in kPa) or volumeGrowth (value in mm3)",
                                Check().oneOf({"pressure", "volumeGrowth"})};
    Attr<double> value{this, "value", 0.0, "kPa|mm3", "Imposed pressure or volume growth at the start of the run"};
    Attr<double> minPressure{this, "minPressure", -kNoLimit, "kPa", "Lowest pressure (default: no limit)"};
    Attr<double> maxPressure{this, "maxPressure", kNoLimit, "kPa", "Highest pressure (default: no limit)"};
    Attr<double> minVolumeGrowth{this, "minVolumeGrowth", -kNoLimit, "mm3", "Lowest volume growth V - V0 (default: no limit)"};
    Attr<double> maxVolumeGrowth{this, "maxVolumeGrowth", kNoLimit, "mm3", "Highest volume growth V - V0 (default: no limit)"};
    Attr<double> maxVolumeGrowthVariation{this, "maxVolumeGrowthVariation", kNoLimit, "mm3",
                                          "Largest change of the volume growth per sample (default: no limit)", Check().nonNegative()};
    Attr<bool> flipNormal{this, "flipNormal", false, "", "true: the triangles' normals point into the air; reverse them"};
    Attr<bool> allowOpen{this, "allowOpen", false, "",
                         "true: accept a surface that is not closed (open on purpose: its volume is the cone from the origin "
                         "over the triangles, right when the openings lie in planes through the origin)"};
    Attr<double> volume{this, "volume", 0.0, "mm3", "The cavity's volume at rest V0", Check().output()};

    void init(Scene& scene) override;
    Units getUnits() const override { return {"kPa", "mm3", "mm3"}; }
    double getRestVolume() const { return restVolume_; }
    // V(x) and V(x) - V0 for body positions x (3n).
    double calcMeasure(const Eigen::VectorXd& x) const override;
    double calcDisplacement(const Eigen::VectorXd& x) const override { return calcMeasure(x) - restVolume_; }
    Eigen::VectorXd calcPointRow(const Eigen::VectorXd& x) const override;
    // -p d2V/dx2 on the body DOFs that the cavity's points move (J selects them, G holds the
    // mapped Hessian there), so that its size is at most the body's.
    int getGeometricStiffnessRows() const override { return static_cast<int>(stiffnessDofs_.size()); }
    void calcGeometricStiffness(const Eigen::VectorXd& x, double pressure, Eigen::Ref<Eigen::MatrixXd> J,
                                Eigen::Ref<Eigen::MatrixXd> G) const override;
    bool hasSparseStiffness() const override { return true; }
    void forEachStiffnessBlock(const Eigen::VectorXd& x, double pressure,
                               const std::function<void(int, int, const Eigen::Matrix3d&)>& add) const override;
    // The node pairs of those blocks (SoftStiffnessCouplings), when `body` is the body it acts on.
    void addStiffnessCouplings(const Component& body, std::vector<fem::NodePair>& pairs) const override;
    fem::ActuatorLimits getLimits() const override {
        return {minPressure.get(), maxPressure.get(), minVolumeGrowth.get(), maxVolumeGrowth.get(), maxVolumeGrowthVariation.get()};
    }
    ActuatorCommand getInitialCommand() const override {
        return {valueType.get() == "volumeGrowth" ? ActuatorCommand::Kind::Displacement : ActuatorCommand::Kind::Force, value.get()};
    }

private:
    // The selected points' positions at x, as 3k coordinates in triangle numbering.
    Eigen::VectorXd calcSurfacePositions(const Eigen::VectorXd& x) const;

    std::vector<fem::Triangle> surface_;  // triangles on the selected points (0..k-1), oriented out of the air
    double restVolume_ = 0;
    // Calls use(node, weight) for the body nodes that move selected point k (its barycentric terms).
    template <class Use>
    void forEachNodeOf(int k, Use&& use) const;

    std::vector<int> stiffnessDofs_;      // body DOFs moved by the cavity's points, ascending
};

}  // namespace soro
