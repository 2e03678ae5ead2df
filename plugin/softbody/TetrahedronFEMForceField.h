#pragma once
// Linear elasticity on the tetrahedra of the node's mesh, as SOFA's TetrahedronFEMForceField:
//   method="small": small strain, K constant;
//   method="large": corotational, element rotation from the deformed edge frame;
//   method="polar": corotational, element rotation from the polar decomposition F = R S.
// formulation (large, polar) = "sofa": SOFA's force f_e = -R K0_e (R^T x_e - x0_e) and tangent
// R K0_e R^T (for "large" the force is not the gradient of an energy); "energy": the exact
// gradient of the corotated energy and its exact Hessian, including the derivative of R
// (docs/fem.md). method="small" takes no formulation.
// youngModulus (kPa) and poissonRatio (in [0, 0.5)) are one value or one per tetrahedron.
//
// Both force fields act on the tetrahedra of their node's mesh and the MechanicalObject of their
// node. In a node without a MechanicalObject (a child node of the body), they act on that of the
// nearest ancestor node holding one, as SOFA's context lookup does, with the tetrahedra of their own
// node's mesh: a subset of the body's (its node count and positions are the body's; each
// tetrahedron one of the body's, checked by the body's solver), added to the body's other force
// fields (softbody/BodyForceFields.h: SoftRobots' stiffer layer on a BoxROI's tetrahedraInROI).
#include "core/Component.h"
#include "softbody/SoftBodyParts.h"

#include <memory>

namespace soro {

class TetrahedronFEMForceField : public Component, public SoftForceField {
public:
    Attr<std::string> method{this, "method", "large", "", "small (linear), large (corotational, edge frame) or polar (corotational, polar decomposition)",
                             Check().oneOf({"small", "large", "polar"})};
    Attr<std::string> formulation{this, "formulation", "sofa", "",
                                  "large and polar: sofa (SOFA's force -R K0 (R^T x - x0) and tangent R K0 R^T: gives SOFA's "
                                  "equilibrium on scenes ported from SOFA; cheaper; for large the force has no potential and "
                                  "Newton converges linearly) or energy (exact gradient and Hessian of the corotated energy, "
                                  "derivative of R included: quadratic Newton convergence and energy-conserving dynamics, at "
                                  "the cost of the rotation terms; its tangent can be indefinite under strong compression)",
                                  Check().oneOf({"sofa", "energy"})};
    Attr<std::vector<double>> youngModulus{this, "youngModulus", {}, "kPa", "Young's modulus E: one value or one per tetrahedron", Check().required().positive()};
    Attr<std::vector<double>> poissonRatio{this, "poissonRatio", {0.3}, "", "Poisson ratio: one value or one per tetrahedron, in [0, 0.5)",
                                           Check().atLeast(0.0).lessThan(0.5)};

    void init(Scene& scene) override;
    const fem::TetForceField& getForceField() const override { return *forceField_; }

private:
    std::unique_ptr<fem::TetForceField> forceField_;
};

// Hyperelastic tetrahedra: NeoHookean W = C10 (I1bar - 3) + (J - 1)^2 / D1 with C10 = mu/2,
// D1 = 2/K, or St Venant-Kirchhoff W = mu tr(E^2) + lambda/2 tr(E)^2; constants from
// youngModulus/poissonRatio or from mu/bulk. A NeoHookean element inverted during Newton
// iterations is backed off by the line search or reported (docs/fem.md).
class TetrahedronHyperelasticFEMForceField : public Component, public SoftForceField {
public:
    Attr<std::string> material{this, "material", "NeoHookean", "", "NeoHookean or StVenantKirchhoff",
                               Check().oneOf({"NeoHookean", "StVenantKirchhoff"})};
    Attr<std::vector<double>> youngModulus{this, "youngModulus", {}, "kPa", "Young's modulus E (with poissonRatio)", Check().positive()};
    Attr<std::vector<double>> poissonRatio{this, "poissonRatio", {}, "", "Poisson ratio in [0, 0.5) (with youngModulus)", Check().atLeast(0.0).lessThan(0.5)};
    Attr<std::vector<double>> mu{this, "mu", {}, "kPa", "Shear modulus (with bulk, instead of youngModulus/poissonRatio)", Check().positive()};
    Attr<std::vector<double>> bulk{this, "bulk", {}, "kPa", "Bulk modulus K (with mu)", Check().positive()};

    void init(Scene& scene) override;
    const fem::TetForceField& getForceField() const override { return *forceField_; }

private:
    std::unique_ptr<fem::TetForceField> forceField_;
};

}  // namespace soro
