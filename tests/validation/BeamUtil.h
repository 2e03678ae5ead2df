#pragma once
// Helpers of the cantilever validation tests: load a scene of scenes/beam/ with overrides, run it,
// read the tip deflection back from the MechanicalObject state.
#include "../core/SceneTestUtil.h"

#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <Eigen/Core>

#include <cmath>

namespace soro::test {

// The beam of scenes/beam/: 100 x 10 x 10 mm, E = 150 kPa, nu = 0.45, clamped at x = 0.
constexpr double kLength = 100.0, kWidth = 10.0, kHeight = 10.0;  // mm
constexpr double kYoung = 150.0, kPoisson = 0.45;                  // kPa, -
constexpr double kDensity = 1e-6;                                   // kg/mm^3

// Independent reference: Timoshenko beam theory for a tip load F on a cantilever of rectangular
// section (Timoshenko & Goodier; Cowper 1966 for the shear coefficient),
//   delta = F L^3 / (3 E I) + F L / (kappa G A),  I = b h^3 / 12,  G = E / (2 (1 + nu)),
//   kappa = 10 (1 + nu) / (12 + 11 nu).
inline double timoshenkoTipDeflection(double force) {
    const double I = kWidth * std::pow(kHeight, 3) / 12.0, A = kWidth * kHeight;
    const double G = kYoung / (2.0 * (1.0 + kPoisson));
    const double kappa = 10.0 * (1.0 + kPoisson) / (12.0 + 11.0 * kPoisson);
    return force * std::pow(kLength, 3) / (3.0 * kYoung * I) + force * kLength / (kappa * G * A);
}

inline std::string beamFile(const std::string& name) { return scenePath("beam/" + name); }

inline std::unique_ptr<Scene> loadBeam(const std::string& scene, std::vector<AttributeOverride> overrides = {}) {
    SceneOptions options;
    options.overrides = std::move(overrides);
    return Scene::loadFile(beamFile(scene), options);
}

inline MechanicalObject& beamBody(Scene& scene) {
    auto* body = dynamic_cast<MechanicalObject*>(scene.findComponent("Beam/dofs"));
    if (!body) throw std::runtime_error("no Beam/dofs in " + scene.getFile());
    return *body;
}

// Runs `samples` samples from the initial state; returns the positions (3n, mm).
inline Eigen::VectorXd runBeam(Scene& scene, long samples, const std::string& output) {
    Simulation simulation(scene);
    RunOptions options;
    options.samples = samples;
    options.outputDirectory = freshDirectory(output).string();
    simulation.run(options);
    return beamBody(scene).getState(simulation.getState()).x;
}

// Mean displacement along z of the nodes of the tip face (rest x = L), mm (negative: down).
inline double tipDisplacementZ(const Eigen::VectorXd& rest, const Eigen::VectorXd& x) {
    double sum = 0;
    int count = 0;
    for (int i = 0; i < rest.size() / 3; ++i)
        if (rest[3 * i] > kLength - 1e-3) {
            sum += x[3 * i + 2] - rest[3 * i + 2];
            ++count;
        }
    return count ? sum / count : NAN;
}

}  // namespace soro::test
