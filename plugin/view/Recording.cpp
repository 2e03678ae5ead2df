#include "view/Recording.h"

#include "constraint/CableBase.h"
#include "constraint/ConstraintSolver.h"
#include "constraint/PositionEffector.h"
#include "control/Controller.h"
#include "control/RigidBallDisturbance.h"
#include "core/Scene.h"
#include "core/StateReporter.h"
#include "core/SystemBuilder.h"
#include "fem/CavityVolume.h"
#include "fem/TetForceField.h"
#include "io/OutputFiles.h"
#include "multibody/RigidBody.h"
#include "softbody/MechanicalObject.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace soro {

TetSurface calcTetSurface(const std::vector<fem::Tet>& tetrahedra, const Eigen::VectorXd& positions) {
    // The boundary faces, outward at the rest positions, renumbered over the surface nodes.
    TetSurface surface;
    std::vector<std::array<int, 3>> triangles = fem::calcTetBoundary(tetrahedra, positions);
    for (const auto& t : triangles)
        for (int i : t) surface.nodes.push_back(i);
    std::sort(surface.nodes.begin(), surface.nodes.end());
    surface.nodes.erase(std::unique(surface.nodes.begin(), surface.nodes.end()), surface.nodes.end());
    for (auto& t : triangles) {
        for (int& i : t) i = static_cast<int>(std::lower_bound(surface.nodes.begin(), surface.nodes.end(), i) - surface.nodes.begin());
        surface.triangles.push_back(t);
    }
    return surface;
}

namespace {

// A node's path for display ("/Plant"), or the component's name at the root.
std::string nodeName(const Component& c) {
    const std::string path = c.getNode() ? c.getNode()->getPath() : "";
    return path.empty() || path == "/" ? c.getName() : path;
}

bool isRigidBodyReporter(const StateReporter& reporter) {
    const std::vector<std::string> columns = reporter.getColumnNames();
    static const char* kPose[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
    if (columns.size() < 7) return false;
    for (int i = 0; i < 7; ++i)
        if (columns[static_cast<size_t>(i)] != kPose[i]) return false;
    return true;
}

}  // namespace

ViewRecording::ViewRecording(Scene& scene) : scene_(scene) {
    for (Component* c : scene.getComponents()) {
        if (auto* object = dynamic_cast<MechanicalObject*>(c)) {
            // A soft body: a MechanicalObject with tetrahedra (cable and effector point sets have none).
            BodyForceFields found = findBodyForceFields(*object, scene);
            if (found.tetrahedra.empty()) continue;
            Body body{object, nodeName(*object), calcTetSurface(found.tetrahedra, object->getRestPositions()), std::move(found.fields), {}, found.tetrahedra.size()};
            // The tetrahedra around each surface node, for its von Mises stress.
            body.nodeElements.resize(body.surface.nodes.size());
            for (size_t e = 0; e < found.tetrahedra.size(); ++e)
                for (int node : found.tetrahedra[e]) {
                    auto it = std::lower_bound(body.surface.nodes.begin(), body.surface.nodes.end(), node);
                    if (it != body.surface.nodes.end() && *it == node)
                        body.nodeElements[static_cast<size_t>(it - body.surface.nodes.begin())].push_back(static_cast<int>(e));
                }
            bodies_.push_back(std::move(body));
        } else if (auto* cable = dynamic_cast<const CableBase*>(c)) {
            const int points = static_cast<int>(cable->getSelectedPoints().size()) + 1;
            cables_.push_back({cable, cable->getPath(), points});
        } else if (auto* effector = dynamic_cast<const PositionEffector*>(c)) {
            effectors_.push_back({effector, effector->getPath(), static_cast<int>(effector->getSelectedPoints().size())});
        } else if (auto* controller = dynamic_cast<const Controller*>(c)) {
            // Goals and measurements as points when every effector row triple is x, y, z of a point.
            int rows = 0, points = 0;
            for (const PositionEffector* e : controller->getSolver().getEffectors()) {
                rows += e->getRowCount();
                points += static_cast<int>(e->getSelectedPoints().size());
            }
            if (rows == 3 * points && points > 0) goals_.push_back({controller, controller->getPath(), points});
        } else if (auto* ball = dynamic_cast<const RigidBallDisturbance*>(c)) {
            balls_.push_back(ball);
        } else if (auto* reporter = dynamic_cast<const StateReporter*>(c); reporter && isRigidBodyReporter(*reporter)) {
            rigid_.push_back({c, reporter, c->getPath()});
        }
    }
    // The frame's size, in the order of Recording.h.
    frameFloats_ = 1;
    for (const Body& b : bodies_) frameFloats_ += 4 * static_cast<int>(b.surface.nodes.size());
    for (const Cable& c : cables_) frameFloats_ += 3 * c.points;
    for (const Effector& e : effectors_) frameFloats_ += 3 * e.points;
    for (const Goal& g : goals_) frameFloats_ += 6 * g.points;
    frameFloats_ += 6 * static_cast<int>(balls_.size()) + 7 * static_cast<int>(rigid_.size());
}

std::string ViewRecording::formatDescription() const {
    using nlohmann::json;
    json out;
    out["format"] = "soro-view";
    out["version"] = 1;
    out["scene"] = scene_.getName();
    out["dt"] = scene_.getSamplePeriod();
    out["frameFloats"] = frameFloats_;
    // Up on screen: against the root's gravity (z without gravity).
    const Vec3 g = scene_.getRoot().gravity.get();
    const Vec3 up = g.norm() > 0 ? Vec3(-g / g.norm()) : Vec3::UnitZ();
    out["up"] = {up[0], up[1], up[2]};
    json bodies = json::array();
    for (const Body& b : bodies_) {
        const Eigen::VectorXd& rest = b.object->getRestPositions();
        std::vector<double> restSurface;
        for (int i : b.surface.nodes)
            for (int a = 0; a < 3; ++a) restSurface.push_back(rest[3 * i + a]);
        std::vector<int> triangles;
        for (const auto& t : b.surface.triangles) triangles.insert(triangles.end(), t.begin(), t.end());
        bodies.push_back({{"name", b.name}, {"nodes", b.surface.nodes}, {"rest", restSurface}, {"triangles", triangles},
                          {"vonMises", !b.forceFields.empty()}});
    }
    out["bodies"] = bodies;
    json cables = json::array();
    for (const Cable& c : cables_) cables.push_back({{"name", c.name}, {"points", c.points}});
    out["cables"] = cables;
    json effectors = json::array();
    for (const Effector& e : effectors_) effectors.push_back({{"name", e.name}, {"points", e.points}});
    out["effectors"] = effectors;
    json goals = json::array();
    for (const Goal& g : goals_) goals.push_back({{"name", g.name}, {"points", g.points}});
    out["goals"] = goals;
    // Balls drawn as steel spheres of their mass (7.8e-6 kg/mm^3).
    json balls = json::array();
    for (const RigidBallDisturbance* b : balls_) balls.push_back({{"name", b->getPath()}, {"radius", std::cbrt(3 * b->mass.get() / (4 * M_PI * 7.8e-6))}});
    out["balls"] = balls;
    json rigid = json::array();
    for (const Rigid& r : rigid_) {
        json body = {{"name", r.name}, {"shape", "none"}};
        // The shape of a RigidBody, in its frame (a cylinder along z).
        if (const auto* b = dynamic_cast<const RigidBody*>(r.component)) {
            body["shape"] = b->shape.get();
            body["radius"] = b->radius.get();
            body["height"] = b->height.get();
            body["size"] = {b->size.get()[0], b->size.get()[1], b->size.get()[2]};
        }
        rigid.push_back(body);
    }
    out["rigidBodies"] = rigid;
    return out.dump() + "\n";
}

namespace {

class ViewRecordingTask : public SampleTask {
public:
    ViewRecordingTask(const ViewRecording& model, const RunContext& context)
        : model_(model), context_(context), directory_(std::filesystem::path(context.outputDirectory) / "view") {
        std::filesystem::create_directories(directory_);
        const std::filesystem::path description = directory_ / "recording.json";
        const std::filesystem::path temporary = directory_ / "recording.json.tmp";
        {
            std::FILE* f = std::fopen(temporary.c_str(), "wb");
            const std::string text = model.formatDescription();
            if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
                throw std::runtime_error("viewer recording: cannot write " + temporary.string());
        }
        std::filesystem::rename(temporary, description);
        framesPath_ = directory_ / "frames.f32";
        frames_ = std::fopen(framesPath_.c_str(), "wb");
        if (!frames_) throw std::runtime_error("viewer recording: cannot write " + framesPath_.string());
        frame_.reserve(static_cast<size_t>(model.getFrameFloats()));
    }
    ~ViewRecordingTask() override {
        if (frames_) std::fclose(frames_);
    }
    Phase getPhase() const override { return Phase::Output; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        frame_.clear();
        frame_.push_back(static_cast<float>(sample.time));
        auto push = [&](const Eigen::Vector3d& p) {
            for (int a = 0; a < 3; ++a) frame_.push_back(static_cast<float>(p[a]));
        };
        const float nan = std::numeric_limits<float>::quiet_NaN();
        // Soft bodies: surface positions, then the von Mises stress per surface node.
        for (const ViewRecording::Body& b : model_.getBodies()) {
            const Eigen::VectorXd& x = b.object->getState(state).x;
            for (int i : b.surface.nodes) push(x.segment<3>(3 * i));
            stress_.assign(b.forceFields.empty() ? 0 : b.elementCount, 0.0);
            for (const BodyForceField& ff : b.forceFields) {
                const std::vector<double> s = ff.field->calcVonMisesStress(x);
                for (size_t e = 0; e < s.size(); ++e) stress_[static_cast<size_t>(ff.bodyElements[e])] += s[e];
            }
            for (const std::vector<int>& elements : b.nodeElements) {
                double sum = 0;
                int count = 0;
                for (int e : elements)
                    if (static_cast<size_t>(e) < stress_.size() && std::isfinite(stress_[static_cast<size_t>(e)])) {
                        sum += stress_[static_cast<size_t>(e)];
                        ++count;
                    }
                frame_.push_back(count ? static_cast<float>(sum / count) : 0.0f);
            }
        }
        // Cables: the pull point (or the first point again), then the points from the pulled end.
        for (const ViewRecording::Cable& c : model_.getCables()) {
            const ConstraintPoints& points = c.cable->getPoints();
            points.calcPositions(points.getBody().getState(state).x, positions_);
            const std::vector<int>& selected = c.cable->getSelectedPoints();
            if (c.cable->hasPullPoint.get()) push(c.cable->pullPoint.get());
            else push(positions_[static_cast<size_t>(selected.front())]);
            for (int i : selected) push(positions_[static_cast<size_t>(i)]);
        }
        // Effectors.
        for (const ViewRecording::Effector& e : model_.getEffectors())
            for (const Vec3& p : e.effector->calcPositions(e.effector->getPoints().getBody().getState(state).x)) push(p);
        // Controllers: goal and measured points of their last control sample.
        for (const ViewRecording::Goal& g : model_.getGoals()) {
            const auto* task = dynamic_cast<const ControllerTask*>(context_.findTask(*g.controller));
            const bool have = task && !task->getHistory().empty() && task->getLast().goal.size() == 3 * g.points &&
                              task->getLast().measured.size() == 3 * g.points;
            for (int which = 0; which < 2; ++which)
                for (int i = 0; i < 3 * g.points; ++i)
                    frame_.push_back(have ? static_cast<float>((which == 0 ? task->getLast().goal : task->getLast().measured)[i]) : nan);
        }
        // Balls: the pivot and the centre.
        for (const RigidBallDisturbance* ball : model_.getBalls()) {
            push(ball->calcPivot(ball->getEffector().getPoints().getBody().getState(state).x));
            push(ball->getState(state).position);
        }
        // Rigid bodies: position and quaternion.
        for (const ViewRecording::Rigid& r : model_.getRigidBodies()) {
            values_.clear();
            r.reporter->appendColumnValues(model_.getScene().getSystem(), state, values_);
            for (int i = 0; i < 7; ++i) frame_.push_back(static_cast<float>(values_[static_cast<size_t>(i)]));
        }
        if (frame_.size() != static_cast<size_t>(model_.getFrameFloats()))
            throw std::logic_error("viewer recording: frame of " + std::to_string(frame_.size()) + " values, expected " +
                                   std::to_string(model_.getFrameFloats()));
        if (std::fwrite(frame_.data(), sizeof(float), frame_.size(), frames_) != frame_.size() || std::fflush(frames_) != 0)
            throw std::runtime_error("viewer recording: cannot write " + framesPath_.string());
    }

    void finish(const SampleInfo&, const SimTK::State&) override {
        if (frames_ && std::fclose(frames_) != 0) {
            frames_ = nullptr;
            throw std::runtime_error("viewer recording: cannot close " + framesPath_.string());
        }
        frames_ = nullptr;
    }

private:
    const ViewRecording& model_;
    RunContext context_;
    std::filesystem::path directory_, framesPath_;
    std::FILE* frames_ = nullptr;
    std::vector<float> frame_;
    std::vector<Vec3> positions_;
    std::vector<double> values_;
    std::vector<double> stress_;  // per body tetrahedron, kPa
};

}  // namespace

std::unique_ptr<SampleTask> ViewRecording::makeTask(const RunContext& context) const {
    return std::make_unique<ViewRecordingTask>(*this, context);
}

}  // namespace soro
