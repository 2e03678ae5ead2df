// Every scene in scenes/ (recursively, *.xml, except the parts in include/ folders and the sweep
// files, tested in tests/sweep) loads and runs a few samples without error, and its
// soft bodies stay finite (SoftRobots runs all its example scenes in CI). examples/ is tested in
// tests/examples.
#include "../core/SceneTestUtil.h"

#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

using namespace soro;
using namespace soro::test;

namespace {

// A sweep file (root element <Sweep>), not a scene.
bool isSweepFile(const std::filesystem::path& path) {
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return text.find("<Sweep ") != std::string::npos;
}

std::vector<std::filesystem::path> allScenes() {
    std::vector<std::filesystem::path> scenes;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(SORO_SOURCE_DIR) + "/scenes"))
        // include/ folders hold parts of scenes (<Include>), not scenes.
        if (entry.is_regular_file() && entry.path().extension() == ".xml" && entry.path().parent_path().filename() != "include" &&
            !isSweepFile(entry.path()))
            scenes.push_back(entry.path());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

// Scenes too large to step here run on a coarser generated grid, the rest of their XML unchanged
// (scenes/bench/box5k.xml is the same set-up at its own size).
SceneOptions optionsFor(const std::filesystem::path& path) {
    SceneOptions options;
    if (path.filename() == "box20k.xml") options.overrides.push_back({"Box/grid.n", "5 5 25"});
    return options;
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
        if (auto missing = missingSharedData(path)) {
            std::printf("skipped %s: reference data %s is absent\n", path.string().c_str(), missing->string().c_str());
            continue;
        }
        std::unique_ptr<Scene> scene;
        try {
            scene = Scene::loadFile(path.string(), optionsFor(path));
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
