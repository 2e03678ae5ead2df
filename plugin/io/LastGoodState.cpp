#include "io/LastGoodState.h"

#include "core/Sample.h"
#include "core/Scene.h"
#include "io/VTKExporter.h"
#include "io/WriteState.h"
#include "softbody/MechanicalObject.h"

#include <algorithm>
#include <filesystem>

namespace soro {

std::vector<std::string> writeFallbackLastGoodState(const Scene& scene, const SimTK::State& state, const SampleInfo&,
                                                    const std::string& outputDirectory, const std::vector<FallbackSoftBody>& softBodies) {
    const std::filesystem::path directory = outputDirectory;
    std::filesystem::create_directories(directory);
    std::vector<std::string> files;

    // Soft bodies: one .vtu each, named after the node when there are several.
    for (const FallbackSoftBody& soft : softBodies) {
        std::string name = "last_good_state";
        if (softBodies.size() > 1) {
            std::string path = soft.owner->getNode()->getPath().substr(1);
            std::replace(path.begin(), path.end(), '/', '_');
            name += "_" + path;
        }
        const VtuFormatter formatter(*soft.body, *soft.tetrahedra, {"displacement", "velocity"});
        const std::filesystem::path file = directory / (name + ".vtu");
        writeFileAtomically(*soft.owner, file, formatter.format(state));
        files.push_back(file.string());
    }

    // Rigid bodies: the WriteState rigid-body format, one row.
    std::vector<const Component*> reporters;
    collectStateReporters(scene.getRoot(), reporters);
    if (!reporters.empty()) {
        std::string text = makeRigidBodyHeader(scene, reporters, false);
        std::vector<double> values;
        appendRigidBodyValues(scene.getSystem(), reporters, false, state, values);
        appendCsvRow(text, values.data(), values.size());
        const std::filesystem::path file = directory / "last_good_state.csv";
        writeFileAtomically(*reporters.front(), file, text);
        files.push_back(file.string());
    }
    return files;
}

}  // namespace soro
