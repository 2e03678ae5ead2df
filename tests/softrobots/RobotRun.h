#pragma once
// A run of one of the scenes of scenes/softrobots/ keeping the constraint space of every sample,
// and the skip for reference data outside the repository (tests/softrobots).
#include "../core/SceneTestUtil.h"

#include "constraint/ConstraintSolver.h"
#include "solver/Simulation.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace soro::test {

inline std::filesystem::path sharedData(const std::string& relative) { return std::filesystem::path(SORO_SHARED_DIR) / "data" / relative; }

#define SKIP_WITHOUT(relative)                                                                      \
    do {                                                                                            \
        if (!std::filesystem::exists(sharedData(relative)))                                         \
            GTEST_SKIP() << sharedData(relative) << " is absent (reference data, not part of soro)"; \
    } while (0)

// A run of one of the scenes of scenes/softrobots/, keeping the constraint space of every sample.
struct RobotRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;
    std::vector<ConstraintSpace> samples;

    RobotRun(const std::string& sceneName, const std::string& solverPath, long count,
             const std::vector<AttributeOverride>& overrides = {}) {
        SceneOptions options;
        options.overrides = overrides;
        scene = Scene::loadFile(scenePath("softrobots/" + sceneName), options);
        simulation = std::make_unique<Simulation>(*scene);
        const Component& solver = *scene->findComponent(solverPath);
        RunOptions run;
        run.samples = count;
        run.outputDirectory = freshDirectory("softrobots/" + sceneName).string();
        run.progress = [&](const SampleInfo&, long) {
            samples.push_back(dynamic_cast<const ConstraintSolverTask&>(*simulation->findTask(solver)).getConstraintSpace());
        };
        simulation->run(run);
    }
    const ConstraintSpace& last() const { return samples.back(); }
    // The largest motion of the effector rows over the last `window` samples (mm): how still it is.
    double effectorMotionOverLast(size_t window) const {
        double largest = 0;
        for (size_t k = samples.size() - window; k < samples.size(); ++k)
            largest = std::max(largest, (samples[k].deltaE - last().deltaE).cwiseAbs().maxCoeff());
        return largest;
    }
};

inline std::string format(const Eigen::VectorXd& v) {
    std::string text;
    char buffer[32];
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        std::snprintf(buffer, sizeof buffer, "%s%.7g", i ? ", " : "", v[i]);
        text += buffer;
    }
    return "(" + text + ")";
}

}  // namespace soro::test
