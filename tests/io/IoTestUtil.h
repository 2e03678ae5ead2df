#pragma once
// Helpers for the output tests: a dynamic soft beam scene, running it, locating tokens in XML.
#include "../core/SceneTestUtil.h"
#include "../softbody/SoftTestUtil.h"

#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <Eigen/Core>

namespace soro::test {

// A 40 x 10 x 10 mm beam mesh (4 x 1 x 1 cells) written once per test directory.
inline std::filesystem::path writeBeamMesh(const std::filesystem::path& dir) {
    auto path = dir / "beam.vtk";
    writeBoxVtk(path.string(), fem::Vec3(40, 10, 10), 4, 1, 1);
    return path;
}

// A dynamic cantilever clamped at x = 0 with a tip load, and `outputs` in its node "Beam".
inline std::string beamScene(const std::filesystem::path& mesh, const std::string& outputs) {
    return R"(<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <MeshLoader name="loader" filename=")" +
           mesh.string() + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="ff" method="large" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <BoxROI name="tip" box="39.999 -1 -1 41 11 11"/>
        <ConstantForceField indices="@tip.indices" totalForce="0 0 -1"/>
        <EulerImplicitSolver/>
)" + outputs + R"(
    </Node>
</Node>
)";
}

inline MechanicalObject& beamBody(Scene& scene) { return dynamic_cast<MechanicalObject&>(*scene.findComponent("Beam/dofs")); }

// Runs `samples` samples into `outputDirectory`; `progress` (optional) is called after each one.
inline void runScene(Simulation& simulation, long samples, const std::filesystem::path& outputDirectory,
                     std::function<void(const SampleInfo&, long)> progress = {}) {
    RunOptions options;
    options.samples = samples;
    options.outputDirectory = outputDirectory.string();
    options.progress = std::move(progress);
    simulation.run(options);
}

// Positions x_k (3n) at samples 0..samples of the scene, taken one sample per run (a run
// continues from the State of the previous one, so this is the same trajectory).
inline std::vector<Eigen::VectorXd> recordPositions(const std::string& xml, long samples, const std::filesystem::path& dir) {
    auto scene = Scene::loadText(xml, "record.xml");
    Simulation simulation(*scene);
    const MechanicalObject& body = beamBody(*scene);
    std::vector<Eigen::VectorXd> x{body.getState(simulation.getState()).x};
    for (long k = 1; k <= samples; ++k) {
        runScene(simulation, 1, dir);
        x.push_back(body.getState(simulation.getState()).x);
    }
    return x;
}

}  // namespace soro::test
