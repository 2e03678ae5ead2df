#pragma once
// The nodes of a soft body (SOFA's MechanicalObject): rest positions (model) and the current
// positions and velocities (state). The state is one Simbody discrete variable holding
// x and v (3n each, node-major, mm and mm/s), so copying or restoring a Simbody State restores
// the soft body too; it is not a tree of mobilized bodies (design.md: far too slow).
//
// Positions come from a mesh (`src="@loader"`) or a list (`position="@loader.position"`), then
// the transform: scale, rotation (x, then y, then z, degrees; also SOFA's rx ry rz), translation
// (also dx dy dz). The node order is the mesh file's order.
#include "core/Component.h"

#include <Eigen/Core>

#include <iosfwd>

namespace soro {

template <class T>
class DiscreteState;

struct SoftBodyState {
    Eigen::VectorXd x;  // positions, 3n, mm
    Eigen::VectorXd v;  // velocities, 3n, mm/s
};
std::ostream& operator<<(std::ostream& out, const SoftBodyState& s);  // Simbody prints values

class MechanicalObject : public Component {
public:
    Link<Component> src{this, "src", "MeshLoader or MeshTopology", "Mesh to take the node positions from"};
    Attr<std::vector<Vec3>> position{this, "position", {}, "mm", "Node positions (when no src), e.g. @loader.position"};
    Attr<std::vector<Vec3>> velocity{this, "velocity", {}, "mm/s", "Initial velocities: none (zero), one for all, or one per node"};
    Attr<Vec3> translation{this, "translation", Vec3::Zero(), "mm", "Translation of the positions, applied last"};
    Attr<Vec3> rotation{this, "rotation", Vec3::Zero(), "deg", "Rotations about x, then y, then z, applied after scaling"};
    Attr<double> scale{this, "scale", 1.0, "", "Uniform scale, applied first", Check().positive()};
    Attr<double> dx{this, "dx", 0.0, "mm", "SOFA shorthand: translation along x (added to translation)"};
    Attr<double> dy{this, "dy", 0.0, "mm", "SOFA shorthand: translation along y"};
    Attr<double> dz{this, "dz", 0.0, "mm", "SOFA shorthand: translation along z"};
    Attr<double> rx{this, "rx", 0.0, "deg", "SOFA shorthand: rotation about x (added to rotation)"};
    Attr<double> ry{this, "ry", 0.0, "deg", "SOFA shorthand: rotation about y"};
    Attr<double> rz{this, "rz", 0.0, "deg", "SOFA shorthand: rotation about z"};
    Attr<std::vector<Vec3>> rest_position{this, "rest_position", {}, "mm", "Rest positions after the transform", Check().output()};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    void initializeState(const SystemBuilder& builder, SimTK::State& state) const override;

    int getNodeCount() const { return static_cast<int>(rest_.size() / 3); }
    const Eigen::VectorXd& getRestPositions() const { return rest_; }  // 3n
    const SoftBodyState& getState(const SimTK::State& state) const;
    SoftBodyState& updState(SimTK::State& state) const;

private:
    Eigen::VectorXd rest_;
    Eigen::VectorXd initialVelocity_;
    const DiscreteState<SoftBodyState>* variable_ = nullptr;  // owned by the Simbody system
};

// The MechanicalObject of `user`'s node; throws SceneError (at `user`) when there is none or several.
MechanicalObject& findNodeMechanicalObject(const Component& user, Scene& scene);
// The MechanicalObject of the nearest node holding one, `user`'s own or else its ancestors' (SOFA's
// context lookup), for the force fields that may sit in a child node of their body (a subset of its
// tetrahedra, softbody/BodyForceFields.h). Throws SceneError (at `user`) when no node up to the
// root has one, or when that node has several.
MechanicalObject& findBodyMechanicalObject(const Component& user, Scene& scene);

}  // namespace soro
