#include "softbody/MechanicalObject.h"

#include "core/DiscreteState.h"
#include "core/Scene.h"
#include "core/SystemBuilder.h"
#include "mesh/MeshReader.h"
#include "softbody/MeshSource.h"

#include <ostream>

namespace soro {

std::ostream& operator<<(std::ostream& out, const SoftBodyState& s) {
    return out << "SoftBodyState(" << s.x.size() / 3 << " nodes)";
}

void MechanicalObject::init(Scene& scene) {
    // Positions: from the mesh or the list.
    std::vector<Vec3> points;
    if (src.get()) {
        auto* mesh = dynamic_cast<const MeshSource*>(src.get());
        if (!mesh) fail(src, "'" + src.getLinkText() + "' is " + src->describe() + ", not a mesh (MeshLoader or MeshTopology)");
        if (position.isSet()) fail(position, "give either src or position, not both");
        scene.requireInitialized(*src.get());
        points = mesh->getPositions();
    } else {
        points = position.get();
    }
    if (points.empty()) fail("has no nodes: give src=\"@loader\" or position=\"@loader.position\"");
    // The transform, SOFA's order: scale, rotate (x, y, z), translate.
    Vec3 angles = rotation.get() + Vec3(rx.get(), ry.get(), rz.get());
    Vec3 shift = translation.get() + Vec3(dx.get(), dy.get(), dz.get());
    mesh::transformPoints(points, Vec3::Constant(scale.get()), angles, shift);
    rest_position.set(points);
    rest_.resize(3 * static_cast<Eigen::Index>(points.size()));
    for (size_t i = 0; i < points.size(); ++i) rest_.segment<3>(3 * i) = points[i];
    // Initial velocities: none, one for all, or one per node.
    const auto& given = velocity.get();
    initialVelocity_ = Eigen::VectorXd::Zero(rest_.size());
    if (given.size() == 1) {
        for (size_t i = 0; i < points.size(); ++i) initialVelocity_.segment<3>(3 * i) = given[0];
    } else if (given.size() == points.size()) {
        for (size_t i = 0; i < points.size(); ++i) initialVelocity_.segment<3>(3 * i) = given[i];
    } else if (!given.empty()) {
        fail(velocity, "expected 1 or " + std::to_string(points.size()) + " velocities, got " + std::to_string(given.size()));
    }
}

void MechanicalObject::addToSystem(SystemBuilder& builder) {
    variable_ = DiscreteState<SoftBodyState>::add(builder, SoftBodyState{rest_, initialVelocity_});
}

void MechanicalObject::initializeState(const SystemBuilder&, SimTK::State& state) const {
    SoftBodyState& s = updState(state);
    s.x = rest_;
    s.v = initialVelocity_;
}

const SoftBodyState& MechanicalObject::getState(const SimTK::State& state) const { return variable_->get(state); }

SoftBodyState& MechanicalObject::updState(SimTK::State& state) const { return variable_->upd(state); }

namespace {
// The only MechanicalObject of `node`, or nullptr; throws SceneError (at `user`) when it has several.
MechanicalObject* findOnlyMechanicalObject(const Component& user, const Node& node) {
    MechanicalObject* found = nullptr;
    for (const auto& c : node.getComponents())
        if (auto* mo = dynamic_cast<MechanicalObject*>(c.get())) {
            if (found) user.fail("the node " + node.getPath() + " holds several MechanicalObjects; put each soft body in its own node");
            found = mo;
        }
    return found;
}
}  // namespace

MechanicalObject& findNodeMechanicalObject(const Component& user, Scene& scene) {
    MechanicalObject* found = findOnlyMechanicalObject(user, *user.getNode());
    if (!found) user.fail("needs a MechanicalObject in its node (" + user.getNode()->getPath() + ")");
    scene.requireInitialized(*found);
    return *found;
}

MechanicalObject& findBodyMechanicalObject(const Component& user, Scene& scene) {
    for (const Node* node = user.getNode(); node; node = node->getParent())
        if (MechanicalObject* found = findOnlyMechanicalObject(user, *node)) {
            scene.requireInitialized(*found);
            return *found;
        }
    user.fail("needs a MechanicalObject in its node (" + user.getNode()->getPath() + ") or in an ancestor node");
}

}  // namespace soro
