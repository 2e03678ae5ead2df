#pragma once
// Writes state as CSV (docs/outputs.md), in one of two formats chosen by what its node holds.
//
// Rigid-body format (the node holds no MechanicalObject): the state of the StateReporters of its
// node and the nodes below, one row per written sample:
//   time,<body>.x,<body>.y,<body>.z,<body>.qw,...,<body>.wz[,energy.kinetic,energy.potential,energy.total]
// Positions in mm, orientations as unit quaternions (w x y z) of World-from-body, velocities in
// mm/s, angular velocities in rad/s, energies in kg.mm^2/s^2 (= nJ). Columns are named after the
// component, or after its path when the name is not unique in the scene.
//
// Soft-body format (the node holds a MechanicalObject): that body only, one row per node per
// written sample, nodes 0-based in the mesh file's order, u = x - rest (mm):
//   at="every":  sample,time,node,x,y,z,ux,uy,uz
//   at="end":    node,x,y,z,ux,uy,uz            (the last sample of the run, written in finish())
//
// Either format is written every `every` samples (the initial state included) or, with at="end",
// once for the last sample of the run. Numbers are written with 17 significant digits, so they
// read back exactly; the rows of one sample are written whole and flushed.
//
// When the run fails: with at="every", the state of the last completed sample is written in the
// same format (header included) to `<stem>_last_good<ext>` beside the file (state.csv:
// state_last_good.csv); with at="end", to the file itself, as its last sample.
#include "core/Component.h"
#include "core/OutputWriter.h"
#include "io/OutputFiles.h"

#include <cstdio>
#include <filesystem>

namespace soro {

class MechanicalObject;
struct RunContext;

class WriteState : public Component, public OutputWriter {
public:
    Attr<std::string> filename{this, "filename", "state.csv", "", "Output file, relative to the run's output directory"};
    std::vector<OutputName> getOutputNames() const override { return {{filename.get(), &filename}}; }
    Attr<std::string> at{this, "at", "every", "", "When to write: every (every N samples) or end (the last sample of the run only)",
                         Check().oneOf({"every", "end"})};
    Attr<int> every{this, "every", 1, "samples", "Write every N samples (the initial state is always written); with at=\"every\"",
                    Check().atLeast(1)};
    Attr<bool> energy{this, "energy", false, "", "Add kinetic, potential and total energy of the multibody system (rigid-body format)"};

    void init(Scene& scene) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;

    // The soft body written (the node's MechanicalObject), or nullptr for the rigid-body format.
    const MechanicalObject* getSoftBody() const { return softBody_; }

private:
    const MechanicalObject* softBody_ = nullptr;
};

// Helpers shared by the output components of io/ (WriteState, VTKExporter); resolveOutputPath
// and appendNumber, OutputFile and writeFileAtomically are in io/OutputFiles.h.

// The rigid-body format (above) of `reporters` (StateReporter components, in column order): the
// header line, with the energy columns when `energy`, and the values of one sample (State
// realized to Stage::Velocity) appended to `values`.
std::string makeRigidBodyHeader(const Scene& scene, const std::vector<const Component*>& reporters, bool energy);
void appendRigidBodyValues(const SystemBuilder& system, const std::vector<const Component*>& reporters, bool energy,
                           const SimTK::State& state, std::vector<double>& values);
// The StateReporter components of `node` and the nodes below it, in scene order.
void collectStateReporters(const Node& node, std::vector<const Component*>& out);
// Appends one CSV row: the numbers with 17 significant digits, comma separated, and a newline.
void appendCsvRow(std::string& text, const double* values, size_t count);



}  // namespace soro
