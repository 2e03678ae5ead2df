#pragma once
// What the browser viewer (`soro view`, docs/viewer.md) shows of a run, recorded while it runs:
// the scene's geometry once, then one frame per sample.
//
// Files, in <output directory>/view/:
//   recording.json  written when the run starts: the scene name, dt, the layout of a frame and the
//                   geometry that does not change: for each soft body (a MechanicalObject with
//                   tetrahedra) its surface, the triangles that belong to one tetrahedron only
//                   (oriented outward), as indices into its surface nodes, the surface nodes' rest
//                   positions (mm) and their indices in the body; the cables, effectors, controller
//                   goals, balls and rigid bodies with their point counts.
//   frames.f32      one frame per sample, appended and flushed after each one (little-endian
//                   float32, `frameFloats` values): the time (s), then per soft body the surface
//                   nodes' positions (3 per node, mm) and von Mises stress (1 per node, kPa: the mean
//                   over the tetrahedra around the node of the sum of the body's force fields, 0
//                   without a force field), per cable its pull point and points (3 each, from the
//                   pulled end), per effector its points, per controller the goal and the measured
//                   point of each effector point (NaN before its first control sample), per ball its
//                   pivot and centre, per rigid body its position and orientation (x y z qw qx qy qz).
// The number of frames is the file's size over 4 frameFloats, so a run that stops or fails leaves
// a readable recording of its completed samples.
#include "core/Sample.h"
#include "fem/ForceField.h"
#include "softbody/BodyForceFields.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace soro {

class Scene;
class MechanicalObject;
class CableBase;
class PositionEffector;
class Controller;
class RigidBallDisturbance;
class StateReporter;

// The surface of a tetrahedral mesh: faces that belong to one tetrahedron only, each oriented so
// that its normal (p1 - p0) x (p2 - p0) points away from its tetrahedron's fourth node.
struct TetSurface {
    std::vector<int> nodes;                      // mesh nodes on the surface, increasing
    std::vector<std::array<int, 3>> triangles;  // indices into `nodes`
};
TetSurface calcTetSurface(const std::vector<fem::Tet>& tetrahedra, const Eigen::VectorXd& positions);

// The model of a recording: what is recorded of a scene, found once (read-only during runs).
class ViewRecording {
public:
    // Finds the scene's soft bodies, cables, effectors, controllers, balls and rigid bodies.
    explicit ViewRecording(Scene& scene);
    // The task recording a run into <context.outputDirectory>/view/.
    std::unique_ptr<SampleTask> makeTask(const RunContext& context) const;
    int getFrameFloats() const { return frameFloats_; }
    // recording.json's text.
    std::string formatDescription() const;

    struct Body {
        const MechanicalObject* object;
        std::string name;
        TetSurface surface;
        std::vector<BodyForceField> forceFields;
        std::vector<std::vector<int>> nodeElements;  // per surface node: the body tetrahedra around it
        size_t elementCount = 0;                     // the body's tetrahedra
    };
    struct Cable {
        const CableBase* cable;
        std::string name;
        int points;  // with the pull point
    };
    struct Effector {
        const PositionEffector* effector;
        std::string name;
        int points;
    };
    struct Goal {
        const Controller* controller;
        std::string name;
        int points;
    };
    struct Rigid {
        const Component* component;
        const StateReporter* reporter;
        std::string name;
    };
    const std::vector<Body>& getBodies() const { return bodies_; }
    const std::vector<Cable>& getCables() const { return cables_; }
    const std::vector<Effector>& getEffectors() const { return effectors_; }
    const std::vector<Goal>& getGoals() const { return goals_; }
    const std::vector<const RigidBallDisturbance*>& getBalls() const { return balls_; }
    const std::vector<Rigid>& getRigidBodies() const { return rigid_; }
    const Scene& getScene() const { return scene_; }

private:
    const Scene& scene_;
    std::vector<Body> bodies_;
    std::vector<Cable> cables_;
    std::vector<Effector> effectors_;
    std::vector<Goal> goals_;
    std::vector<const RigidBallDisturbance*> balls_;
    std::vector<Rigid> rigid_;
    int frameFloats_ = 0;
};

}  // namespace soro
