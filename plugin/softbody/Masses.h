#pragma once
// Masses of the node's soft body.
//   UniformMass: the same mass on every node, totalMass / n or vertexMass (kg).
//   MeshMatrixMass: from massDensity (kg/mm^3, 1000 kg/m^3 = 1e-6) on the node's tetrahedra,
//     consistent M_e,ab = rho V/20 (1 + d_ab) I3, or lumped (row sums) with lumping="true".
// Gravity (node context) acts on the lumped masses: f = m g per node.
#include "core/Component.h"
#include "softbody/SoftBodyParts.h"

#include <memory>

namespace soro {

class MechanicalObject;

class UniformMass : public Component, public SoftMass {
public:
    Attr<double> totalMass{this, "totalMass", 0.0, "kg", "Mass of the whole body, shared equally by the nodes", Check().positive()};
    Attr<double> vertexMass{this, "vertexMass", 0.0, "kg", "Mass of each node (instead of totalMass)", Check().positive()};
    void init(Scene& scene) override;
    void addLumpedMass(Eigen::VectorXd& m) const override;

private:
    std::vector<double> nodeMass_;
};

class MeshMatrixMass : public Component, public SoftMass {
public:
    Attr<std::vector<double>> massDensity{this, "massDensity", {}, "kg/mm^3", "Density: one value or one per tetrahedron",
                                          Check().required().positive()};
    Attr<bool> lumping{this, "lumping", false, "", "Lump the mass matrix (row sums) instead of the consistent one"};
    void init(Scene& scene) override;
    void addLumpedMass(Eigen::VectorXd& m) const override;
    const fem::MeshMatrixMass* getConsistentMass() const override { return lumping.get() ? nullptr : mass_.get(); }
    double getTotalMass() const { return mass_->calcTotalMass(); }

private:
    std::unique_ptr<fem::MeshMatrixMass> mass_;
};

}  // namespace soro
