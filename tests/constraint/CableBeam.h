#pragma once
// The cable beam of the constraint tests: a 100 x 10 x 10 mm cantilever (10 x 2 x 2 box cells,
// E = 150 kPa, nu = 0.45, 10 g, no gravity, dt = 0.01 s) clamped at x = 0, with cables from pull
// points behind the clamp through embedded points (BarycentricMapping), and an effector at the tip
// centre (100 5 5) with goal (100 5 20). Units: mm, kg, s, mN.
#include "../core/SceneTestUtil.h"
#include "../softbody/SoftTestUtil.h"

#include "constraint/ConstraintSolver.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace soro::test {

// One cable of the beam: its node, its CableConstraint's name, the points it runs through (from the
// pulled end to the anchor, mm), its pull point and further attributes (e.g. value="0.2").
struct BeamCable {
    std::string node, name, points, pullPoint, attributes;
};

// The TetrahedronFEMForceField attributes for `method`: "small", "large", "polar" (the default
// formulation, sofa) or "large/energy", "polar/energy" (formulation="energy": the exact tangent,
// for tests that need the stiffness to be the derivative of the force).
inline std::string femMethodAttributes(const std::string& method) {
    const size_t slash = method.find('/');
    if (slash == std::string::npos) return "method=\"" + method + "\"";
    return "method=\"" + method.substr(0, slash) + "\" formulation=\"" + method.substr(slash + 1) + "\"";
}

// The beam with any cables; `extra` is inserted into the Beam node after the ConstraintSolver
// (e.g. a JacobianAnalysis). `method` as femMethodAttributes.
inline std::string cableBeamScene(const std::string& method, const std::vector<BeamCable>& cables,
                                  const std::string& solver = "<StaticSolver/>", const std::string& extra = "") {
    // Every test runs in its own process (ctest -j), several may write the mesh at once: each
    // writes its own copy and renames it into place (atomic), so a reader never sees it missing
    // or half written.
    static const std::filesystem::path mesh = [] {
        const auto dir = std::filesystem::path(SORO_BINARY_DIR) / "test-output" / "cable-beam-mesh";
        std::filesystem::create_directories(dir);
        const auto copy = dir / ("beam.vtk." + std::to_string(::getpid()));
        writeBoxVtk(copy.string(), fem::Vec3(100, 10, 10), 10, 2, 2);
        std::filesystem::rename(copy, dir / "beam.vtk");
        return dir / "beam.vtk";
    }();
    std::string xml = R"(<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <MeshLoader name="loader" filename=")" + mesh.string() + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField )" + femMethodAttributes(method) + R"( youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        )" + solver + R"(
        <ConstraintSolver name="constraints"/>
        )" + extra + "\n";
    for (const BeamCable& c : cables)
        xml += R"(        <Node name=")" + c.node + R"(">
            <MechanicalObject name="points" position=")" + c.points + R"("/>
            <CableConstraint name=")" + c.name + R"(" pullPoint=")" + c.pullPoint + R"(" )" + c.attributes + R"(/>
            <BarycentricMapping/>
        </Node>
)";
    return xml + R"(        <Node name="Tip">
            <MechanicalObject name="points" position="100 5 5"/>
            <PositionEffector name="tip" effectorGoal="100 5 20"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>)";
}

// The two cables of the constraint tests, along the top (north: y = 5, z = 9) and one side
// (east: y = 9, z = 5), each through a via point at x = 50 to an anchor at x = 99.
inline std::string cableBeam(const std::string& method, const std::string& north, const std::string& east,
                             const std::string& solver = "<StaticSolver/>", const std::string& extra = "") {
    return cableBeamScene(method,
                          {{"North", "north", "50 5 9  99 5 9", "-10 5 9", north}, {"East", "east", "50 9 5  99 9 5", "-10 9 5", east}},
                          solver, extra);
}

// A run of a beam scene for `samples` samples: the constraint space of Beam/constraints at the
// last sample and the body's positions. `name` names the scene file and the output directory.
struct BeamResult {
    ConstraintSpace space;
    Eigen::VectorXd x;
};
inline BeamResult runBeamScene(const std::string& xml, long samples, const std::string& name) {
    auto scene = Scene::loadText(xml, name + ".xml");
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = samples;
    options.outputDirectory = freshDirectory(name + "-run").string();
    simulation.run(options);
    auto* task = dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*scene->findComponent("Beam/constraints")));
    auto* body = dynamic_cast<MechanicalObject*>(scene->findComponent("Beam/dofs"));
    return {task->getConstraintSpace(), body->getState(simulation.getState()).x};
}

}  // namespace soro::test
