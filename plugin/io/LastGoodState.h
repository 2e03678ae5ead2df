#pragma once
// The last good state of a failed run whose scene has no output that writes states (no
// VTKExporter, no WriteState): solver/Simulation writes it with this fallback into the run's
// output directory, so a failure never loses the state it had reached (docs/outputs.md, "When a
// run fails"):
//   every soft body driven by a soft-body solver: last_good_state.vtu (the VTKExporter format
//     with the displacement and velocity fields, on the solver's tetrahedra); with several
//     bodies, last_good_state_<node path>.vtu each (the path's '/' as '_');
//   the rigid bodies of the scene (every StateReporter), if any: last_good_state.csv, the
//     WriteState rigid-body format (header and one row).
// The soft bodies are handed in by the caller (solver/Simulation: the bodies of the soft-body
// solvers, with their tetrahedra), so that io/ does not depend on solver/.
// Files are written through a temporary file and a rename. Returns their paths (none when the
// scene has neither); throws std::runtime_error when a file cannot be written.
#include "fem/ForceField.h"

#include <string>
#include <vector>

namespace SimTK {
class State;
}

namespace soro {

class Component;
class MechanicalObject;
class Scene;
struct SampleInfo;

// A soft body to write: its node positions and velocities, its tetrahedra, the component that
// owns it (named in errors, its node's path in the file name).
struct FallbackSoftBody {
    const Component* owner = nullptr;
    const MechanicalObject* body = nullptr;
    const std::vector<fem::Tet>* tetrahedra = nullptr;
};

std::vector<std::string> writeFallbackLastGoodState(const Scene& scene, const SimTK::State& state, const SampleInfo& sample,
                                                    const std::string& outputDirectory, const std::vector<FallbackSoftBody>& softBodies);

}  // namespace soro
