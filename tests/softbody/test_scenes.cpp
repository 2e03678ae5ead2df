// Every scene in scenes/ (recursively, *.xml) loads and runs a few samples without error, and its
// soft bodies stay finite (SoftRobots runs all its example scenes in CI). examples/ is tested in
// tests/examples.
#include "../core/SceneTestUtil.h"

#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <algorithm>
#include <filesystem>

using namespace soro;
using namespace soro::test;

namespace {

std::vector<std::filesystem::path> allScenes() {
    std::vector<std::filesystem::path> scenes;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(SORO_SOURCE_DIR) + "/scenes"))
        if (entry.is_regular_file() && entry.path().extension() == ".xml") scenes.push_back(entry.path());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

}  // namespace

TEST(Scenes, FolderHoldsTheExpectedScenes) {
    auto scenes = allScenes();
    auto has = [&](const std::string& relative) {
        return std::find(scenes.begin(), scenes.end(), std::filesystem::path(scenePath(relative))) != scenes.end();
    };
    EXPECT_TRUE(has("pendulum.xml"));
    EXPECT_TRUE(has("double_pendulum.xml"));
    EXPECT_TRUE(has("beam/cantilever_linear_static.xml"));
    EXPECT_TRUE(has("beam/cantilever_linear_dynamic.xml"));
}

TEST(Scenes, EverySceneLoadsAndRuns) {
    const long samples = 3;
    for (const auto& path : allScenes()) {
        SCOPED_TRACE(path.string());
        std::unique_ptr<Scene> scene;
        try {
            scene = Scene::loadFile(path.string());
        } catch (const SceneError& e) {
            ADD_FAILURE() << "load failed: " << e.what();
            continue;
        }
        Simulation simulation(*scene);
        RunOptions options;
        options.samples = samples;
        options.outputDirectory = freshDirectory("scenes/" + path.stem().string()).string();
        try {
            RunSummary summary = simulation.run(options);
            EXPECT_EQ(summary.samples, samples);
        } catch (const std::exception& e) {
            ADD_FAILURE() << "run failed: " << e.what();
            continue;
        }
        // Soft bodies: positions and velocities finite after the run.
        for (Component* c : scene->getComponents())
            if (auto* body = dynamic_cast<MechanicalObject*>(c)) {
                const SoftBodyState& s = body->getState(simulation.getState());
                EXPECT_TRUE(s.x.allFinite()) << body->describe();
                EXPECT_TRUE(s.v.allFinite()) << body->describe();
            }
    }
}
