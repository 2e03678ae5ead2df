#include "io/VTKExporter.h"

#include "core/Sample.h"
#include "core/Scene.h"
#include "io/WriteState.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"
#include "fem/TetForceField.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace soro {

const std::vector<std::string>& VTKExporter::getFieldNames() {
    static const std::vector<std::string> names{"displacement", "velocity", "vonMises"};
    return names;
}

bool VTKExporter::hasField(const std::string& field) const {
    const auto& list = fields.get();
    return std::find(list.begin(), list.end(), field) != list.end();
}

void VTKExporter::init(Scene& scene) {
    body_ = &findNodeMechanicalObject(*this, scene);
    mesh_ = findNodeMesh(*this, scene);
    if (!mesh_) fail("needs the tetrahedra of its node: add a MeshTopology (or a MeshLoader) to " + getNode()->getPath());
    if (static_cast<int>(mesh_->getPositions().size()) != body_->getNodeCount())
        fail("the node's mesh has " + std::to_string(mesh_->getPositions().size()) + " nodes but " + body_->describe() + " has " +
             std::to_string(body_->getNodeCount()));

    // Field names: a list, so checked here (Check().oneOf applies to single strings).
    const auto& names = getFieldNames();
    for (size_t i = 0; i < fields.get().size(); ++i) {
        const std::string& field = fields.get()[i];
        if (std::find(names.begin(), names.end(), field) == names.end())
            fail(fields, "unknown field '" + field + "'" + didYouMean(field, names) + "; expected displacement, velocity or vonMises");
        if (std::find(fields.get().begin(), fields.get().begin() + i, field) != fields.get().begin() + i)
            fail(fields, "field '" + field + "' is listed twice");
    }

    // vonMises: the force fields of the body, the node's on the mesh's tetrahedra (then the body's
    // tetrahedra are the mesh's, and the child nodes' fields index them).
    if (hasField("vonMises")) {
        BodyForceFields found = findBodyForceFields(*body_, scene);
        for (const BodyForceField& f : found.fields)
            if (!f.isSubset && f.field->getElements().getTetrahedra() != mesh_->getTetrahedra())
                fail(fields, "vonMises: the tetrahedra of " + f.component->describe() + " differ from those of the node's mesh");
        forceFields_ = std::move(found.fields);
        if (forceFields_.empty())
            fail(fields, "vonMises needs a force field in " + getNode()->getPath() +
                             " (a TetrahedronFEMForceField or TetrahedronHyperelasticFEMForceField); without one, "
                             "list the other fields only, e.g. fields=\"displacement\"");
    }

    // Base name: the node's name by default; a .vtu or .pvd extension given by the user is dropped.
    std::filesystem::path base = filename.get().empty() ? getNode()->getName() : filename.get();
    if (base.extension() == ".vtu" || base.extension() == ".pvd") base.replace_extension();
    if (base.filename().empty()) fail(filename, "expected a file name, got '" + filename.get() + "'");
    baseName_ = base.string();
}

namespace {

// Text with & < > " escaped, for XML attribute values.
std::string escapeXml(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

// An ASCII DataArray of doubles, `components` per tuple, one tuple per line.
void appendDataArray(std::string& out, const char* name, int components, const double* values, size_t count) {
    out += "        <DataArray type=\"Float64\"";
    if (name) out += std::string(" Name=\"") + name + "\"";
    out += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"ascii\">\n";
    for (size_t i = 0; i < count; i += components) {
        out += "         ";
        for (int a = 0; a < components; ++a) appendNumber(out, values[i + a], ' ');
        out += '\n';
    }
    out += "        </DataArray>\n";
}

}  // namespace

// ---- VtuFormatter ----

VtuFormatter::VtuFormatter(const MechanicalObject& body, const std::vector<fem::Tet>& tetrahedra, std::vector<std::string> fields,
                           std::vector<BodyForceField> forceFields)
    : body_(body), cellCount_(tetrahedra.size()), fields_(std::move(fields)), forceFields_(std::move(forceFields)) {
    // Connectivity, offsets and types do not change: formatted once.
    std::string connectivity, offsets, types;
    for (size_t e = 0; e < tetrahedra.size(); ++e) {
        for (int a = 0; a < 4; ++a) connectivity += (a ? " " : "         ") + std::to_string(tetrahedra[e][a]);
        connectivity += '\n';
        offsets += ' ' + std::to_string(4 * (e + 1));
        types += " 10";
    }
    cells_ = "      <Cells>\n"
             "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n" + connectivity +
             "        </DataArray>\n"
             "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         " + offsets +
             "\n        </DataArray>\n"
             "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n         " + types +
             "\n        </DataArray>\n"
             "      </Cells>\n";
}

// One .vtu: points, cells and the chosen fields at this state.
std::string VtuFormatter::format(const SimTK::State& state) const {
    const SoftBodyState& soft = body_.getState(state);
    const size_t n = soft.x.size();
    std::string out = "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                      "  <UnstructuredGrid>\n"
                      "    <Piece NumberOfPoints=\"" + std::to_string(body_.getNodeCount()) + "\" NumberOfCells=\"" +
                      std::to_string(cellCount_) + "\">\n";

    // Point data.
    out += "      <PointData>\n";
    bool vonMises = false;
    for (const std::string& field : fields_) {
        if (field == "displacement") {
            Eigen::VectorXd u = soft.x - body_.getRestPositions();
            appendDataArray(out, "displacement", 3, u.data(), n);
        } else if (field == "velocity") {
            appendDataArray(out, "velocity", 3, soft.v.data(), n);
        } else if (field == "vonMises") {
            vonMises = true;
        }
    }
    out += "      </PointData>\n";

    // Cell data: von Mises summed over the force fields on each cell; undefined elements as -1.
    out += "      <CellData>\n";
    if (vonMises) {
        std::vector<double> stress(cellCount_, 0.0);
        for (const BodyForceField& ff : forceFields_) {
            std::vector<double> s = ff.field->calcVonMisesStress(soft.x);
            for (size_t e = 0; e < s.size(); ++e) stress[static_cast<size_t>(ff.bodyElements[e])] += s[e];
        }
        for (double& s : stress)
            if (!std::isfinite(s)) s = -1.0;
        appendDataArray(out, "vonMises", 1, stress.data(), stress.size());
    }
    out += "      </CellData>\n";

    out += "      <Points>\n";
    appendDataArray(out, nullptr, 3, soft.x.data(), n);
    out += "      </Points>\n";
    out += cells_;
    out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    return out;
}

namespace {

class VTKExporterTask : public SampleTask {
public:
    VTKExporterTask(const VTKExporter& component, const RunContext& context)
        : component_(component), pvdPath_(resolveOutputPath(context, component.getBaseName() + ".pvd")),
          stem_(std::filesystem::path(component.getBaseName()).filename().string()),
          formatter_(component.getBody(), component.getMesh().getTetrahedra(), component.fields.get(), component.getForceFields()) {
        // An empty, valid collection from the start.
        writeFileAtomically(component_, pvdPath_, makeCollection());
    }
    Phase getPhase() const override { return Phase::Output; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (sample.index % component_.every.get() != 0) return;
        char suffix[32];
        std::snprintf(suffix, sizeof suffix, "_%06ld.vtu", sample.index);
        const std::string file = stem_ + suffix;
        // The .vtu first, then the collection that lists it.
        writeFileAtomically(component_, pvdPath_.parent_path() / file, formatter_.format(state));
        datasets_.push_back({sample.time, file});
        writeFileAtomically(component_, pvdPath_, makeCollection());
    }

    // <base>_last_good.vtu beside the .pvd, which stays as it is (complete, the regular samples).
    std::vector<std::string> writeLastGoodState(const SampleInfo&, const SimTK::State& state) override {
        const std::filesystem::path path = pvdPath_.parent_path() / (stem_ + "_last_good.vtu");
        writeFileAtomically(component_, path, formatter_.format(state));
        return {path.string()};
    }

private:
    // The .pvd: every file written so far, with its time.
    std::string makeCollection() const {
        std::string out = "<?xml version=\"1.0\"?>\n"
                          "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                          "  <Collection>\n";
        for (const auto& [time, file] : datasets_) {
            out += "    <DataSet timestep=\"";
            appendNumber(out, time, '\0');
            out += "\" group=\"\" part=\"0\" file=\"" + escapeXml(file) + "\"/>\n";
        }
        out += "  </Collection>\n</VTKFile>\n";
        return out;
    }

    const VTKExporter& component_;
    const std::filesystem::path pvdPath_;
    const std::string stem_;  // file name part of the base name
    const VtuFormatter formatter_;
    std::vector<std::pair<double, std::string>> datasets_;
};

}  // namespace

std::unique_ptr<SampleTask> VTKExporter::makeSampleTask(const RunContext& context) const {
    return std::make_unique<VTKExporterTask>(*this, context);
}

}  // namespace soro
