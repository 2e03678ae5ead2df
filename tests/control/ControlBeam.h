#pragma once
// The control beam: the cable beam of tests/constraint/CableBeam.h (100 x 10 x 10 mm, 10 x 2 x 2
// box cells, E = 150 kPa, nu = 0.45, linear 'small' FEM, no gravity, dt = 0.01 s, clamped at
// x = 0, quasi-static StaticSolver, tip effector at (100 5 5)) with CableActuators driven by a
// controller. Cables run from pull points at x = -10 through a via point at x = 50 to an anchor
// at x = 99. Units: mm, kg, s, mN.
#include "../core/SceneTestUtil.h"
#include "../softbody/SoftTestUtil.h"

#include "constraint/ConstraintSolver.h"
#include "control/Controller.h"
#include "solver/Simulation.h"

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace soro::test {

// A cable at (y, z) of the cross-section.
struct ControlCable {
    std::string name;
    double y, z;
    std::string attributes = "";  // on this CableActuator only, e.g. initialForce="6"
};

// Top, east side, bottom, west side: rank(W_ea) = 3 at rest, m = 4 > e = 3 (minimum-norm W_ea^+).
inline std::vector<ControlCable> fourCables() { return {{"north", 5, 9}, {"east", 9, 5}, {"south", 5, 1}, {"west", 1, 5}}; }
// Three cables at 120 degrees around the axis (radius 4 mm): m = e = 3, W_ea invertible, and
// positive tensions reach the goals used here (a cone of bends around the axis).
inline std::vector<ControlCable> threeCables() { return {{"a", 5, 9}, {"b", 5 - 3.4641016, 3}, {"c", 5 + 3.4641016, 3}}; }

inline std::string controlBeamMesh() {
    // Each test process writes its own copy and renames it into place (atomic: ctest -j).
    static const std::string mesh = [] {
        const auto dir = std::filesystem::path(SORO_BINARY_DIR) / "test-output" / "control-beam-mesh";
        std::filesystem::create_directories(dir);
        const auto copy = dir / ("beam.vtk." + std::to_string(::getpid()));
        writeBoxVtk(copy.string(), fem::Vec3(100, 10, 10), 10, 2, 2);
        std::filesystem::rename(copy, dir / "beam.vtk");
        return (dir / "beam.vtk").string();
    }();
    return mesh;
}

// The scene: `controller` (one element, or several) goes in the Beam node after the
// ConstraintSolver; `cableAttributes` on every CableActuator; `effectorGoal` of the tip.
inline std::string controlBeam(const std::vector<ControlCable>& cables, const std::string& controller, const std::string& cableAttributes,
                               const std::string& effectorGoal = "100 5 5") {
    std::string xml = R"(<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <MeshLoader name="loader" filename=")" + controlBeamMesh() + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField method="small" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <StaticSolver/>
        <ConstraintSolver name="constraints" tolerance="1e-12"/>
        )" + controller + "\n";
    for (const ControlCable& c : cables) {
        const std::string y = formatValue(c.y), z = formatValue(c.z);
        xml += R"(        <Node name=")" + c.name + R"(">
            <MechanicalObject name="points" position="50 )" + y + " " + z + " 99 " + y + " " + z + R"("/>
            <CableActuator name=")" + c.name + R"(" pullPoint="-10 )" + y + " " + z + R"(" )" + cableAttributes + " " + c.attributes + R"(/>
            <BarycentricMapping/>
        </Node>
)";
    }
    return xml + R"(        <Node name="Tip">
            <MechanicalObject name="points" position="100 5 5"/>
            <PositionEffector name="tip" effectorGoal=")" + effectorGoal + R"("/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>)";
}

// A run whose tasks stay reachable.
struct ControlRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;

    ControlRun(const std::string& xml, long samples, const std::string& name = "control.xml") {
        scene = Scene::loadText(xml, name);
        simulation = std::make_unique<Simulation>(*scene);
        RunOptions options;
        options.samples = samples;
        options.outputDirectory = freshDirectory("control").string();
        simulation->run(options);
    }
    template <class T>
    T& task(const std::string& path) const {
        auto* t = dynamic_cast<T*>(simulation->findTask(*scene->findComponent(path)));
        if (!t) throw std::runtime_error("no task of the expected type for " + path);
        return *t;
    }
    const ControllerTask& controller(const std::string& path = "Beam/controller") const { return task<ControllerTask>(path); }
    const ConstraintSpace& space() const { return task<ConstraintSolverTask>("Beam/constraints").getConstraintSpace(); }
};

}  // namespace soro::test
