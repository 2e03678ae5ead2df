// libFuzzer target: the XML scene reader up to a built scene (no stepping): parsing, includes,
// every component's attributes and links, meshes named by the scene, the Simbody system. The one
// accepted failure is a SceneError (diagnostics with file, line and column); anything else is a
// finding. The input is placed at SORO_FUZZ_SCENE_PATH, so that relative file names resolve there.
#include "core/Diagnostics.h"
#include "core/Scene.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        std::unique_ptr<soro::Scene> scene = soro::Scene::loadText(text, SORO_FUZZ_SCENE_PATH);
    } catch (const soro::SceneError&) {
    }
    return 0;
}
