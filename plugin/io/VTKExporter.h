#pragma once
// Writes the soft body of its node for ParaView (docs/outputs.md): one VTK XML UnstructuredGrid
// file per exported sample, `<filename>_<sample>.vtu` (sample zero-padded to 6 digits), and the
// collection `<filename>.pvd` listing every file written so far with its time:
//   <VTKFile type="Collection"><Collection><DataSet timestep="t" file="name_000010.vtu"/>...
// Both relative to the run's output directory. A .vtu holds the node positions x at that sample
// (mm, the mesh file's node order), the node's tetrahedra (VTK type 10) and the chosen fields:
//   displacement  point data, 3 components: x - rest (mm)
//   velocity      point data, 3 components: v (mm/s)
//   vonMises      cell data: von Mises stress of each tetrahedron (kPa), from
//                 fem::TetForceField::calcVonMisesStress of the force fields acting on the body:
//                 the node's and those of child nodes on a subset of its tetrahedra
//                 (softbody/BodyForceFields.h). Per tetrahedron, the sum of the values of the fields
//                 acting on it (a stiffer layer's added to its cells only). The fields act in
//                 parallel (same strain), so their stresses add up; the sum of their von Mises
//                 values is that of the summed stress when the stress tensors are proportional
//                 (linear or corotational fields with the same Poisson ratio: SoftRobots' stiffer
//                 layer) and an upper bound otherwise. An element where a model is undefined (an
//                 inverted NeoHookean element) is written as -1.
// ASCII data arrays, 17 significant digits. Each file is written to "<file>.tmp" then renamed,
// and the .pvd is rewritten completely after every exported sample, so whenever the run stops
// the .pvd is a complete XML document listing only complete files.
//
// When the run fails, the state of the last completed sample is written as `<filename>_last_good.vtu`
// (same fields), not listed in the .pvd (which lists the regular samples only).
//
// Needs a MechanicalObject and a mesh (MeshTopology or MeshLoader) in its node, with the same
// number of nodes; vonMises also needs a force field on the body, the node's on the mesh's tetrahedra.
#include "core/OutputWriter.h"
#include "core/Component.h"
#include "fem/ForceField.h"
#include "softbody/BodyForceFields.h"

namespace SimTK {
class State;
}

namespace soro {

class MechanicalObject;
class MeshSource;

// The text of the .vtu files of one soft body (the format above) at given States: the cells are
// formatted once. `fields` are names of VTKExporter::getFieldNames(); vonMises sums `forceFields`
// into the cells of their elements (BodyForceField::bodyElements index `tetrahedra`).
class VtuFormatter {
public:
    VtuFormatter(const MechanicalObject& body, const std::vector<fem::Tet>& tetrahedra, std::vector<std::string> fields,
                 std::vector<BodyForceField> forceFields = {});
    std::string format(const SimTK::State& state) const;

private:
    const MechanicalObject& body_;
    size_t cellCount_;
    std::vector<std::string> fields_;
    std::vector<BodyForceField> forceFields_;
    std::string cells_;  // connectivity, offsets and types
};

class VTKExporter : public Component, public OutputWriter {
public:
    Attr<std::string> filename{this, "filename", "", "",
                               "Base name of the files: writes BASE_000010.vtu (one per sample) and BASE.pvd, relative to the "
                               "run's output directory (default: the node's name)"};
    Attr<int> every{this, "every", 1, "samples", "Export every N samples (the initial state is always exported)", Check().atLeast(1)};
    Attr<std::vector<std::string>> fields{this, "fields", {"displacement", "vonMises"}, "",
                                          "Data written with the positions: any of displacement (mm), velocity (mm/s), vonMises (kPa)"};

    void init(Scene& scene) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;

    // The names accepted in `fields`.
    static const std::vector<std::string>& getFieldNames();

    // Model data found in init().
    const MechanicalObject& getBody() const { return *body_; }
    const MeshSource& getMesh() const { return *mesh_; }
    const std::vector<BodyForceField>& getForceFields() const { return forceFields_; }
    // The base path without extension, relative to the output directory.
    const std::string& getBaseName() const { return baseName_; }
    // BASE.pvd and its BASE_*.vtu (after init).
    std::vector<OutputName> getOutputNames() const override { return {{baseName_ + ".pvd", &filename}, {baseName_ + "_*.vtu", &filename}}; }
    bool hasField(const std::string& field) const;

private:
    const MechanicalObject* body_ = nullptr;
    const MeshSource* mesh_ = nullptr;
    std::vector<BodyForceField> forceFields_;  // for vonMises only
    std::string baseName_;
};

}  // namespace soro
