#include "io/WriteState.h"

#include "core/Sample.h"
#include "core/Scene.h"
#include "core/StateReporter.h"
#include "softbody/MechanicalObject.h"

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>

namespace soro {

// ---- Output helpers shared by the io components ----

void appendCsvRow(std::string& text, const double* values, size_t count) {
    for (size_t i = 0; i < count; ++i) appendNumber(text, values[i], i ? ',' : '\0');
    text += '\n';
}

void collectStateReporters(const Node& node, std::vector<const Component*>& out) {
    for (const auto& c : node.getComponents())
        if (dynamic_cast<const StateReporter*>(c.get())) out.push_back(c.get());
    for (const auto& n : node.getChildren()) collectStateReporters(*n, out);
}

std::string makeRigidBodyHeader(const Scene& scene, const std::vector<const Component*>& reporters, bool energy) {
    // Component names, or paths where a name occurs twice in the scene.
    std::map<std::string, int> uses;
    for (const Component* c : scene.getComponents()) ++uses[c->getName()];
    std::string header = "time";
    for (const Component* c : reporters) {
        std::string prefix = uses[c->getName()] > 1 ? c->getPath().substr(1) : c->getName();
        for (const auto& column : dynamic_cast<const StateReporter*>(c)->getColumnNames()) header += "," + prefix + "." + column;
    }
    if (energy) header += ",energy.kinetic,energy.potential,energy.total";
    return header + "\n";
}

void appendRigidBodyValues(const SystemBuilder& system, const std::vector<const Component*>& reporters, bool energy,
                           const SimTK::State& state, std::vector<double>& values) {
    values.push_back(state.getTime());
    for (const Component* c : reporters) dynamic_cast<const StateReporter*>(c)->appendColumnValues(system, state, values);
    if (energy) {
        const SimTK::MultibodySystem& multibody = system.getSystem();
        multibody.realize(state, SimTK::Stage::Dynamics);
        double kinetic = multibody.calcKineticEnergy(state), potential = multibody.calcPotentialEnergy(state);
        values.insert(values.end(), {kinetic, potential, kinetic + potential});
    }
}

// ---- WriteState ----

void WriteState::init(Scene& scene) {
    // Soft-body format when the node holds a MechanicalObject (exactly one: checked by the finder).
    for (const auto& c : getNode()->getComponents())
        if (dynamic_cast<const MechanicalObject*>(c.get())) softBody_ = &findNodeMechanicalObject(*this, scene);
    if (at.get() == "end" && every.isSet()) fail(every, "has no effect with at=\"end\" (the last sample only is written)");
    if (softBody_ && energy.get())
        fail(energy, "applies to the rigid-body format only; this node holds the soft body " + softBody_->describe());
}

namespace {

class WriteStateTask : public SampleTask {
public:
    WriteStateTask(const WriteState& component, const RunContext& context)
        : component_(component), system_(context.scene.getSystem()), body_(component.getSoftBody()),
          atEnd_(component.at.get() == "end"), path_(resolveOutputPath(context, component.filename.get())),
          file_(component, path_) {
        if (!body_) collectStateReporters(*component.getNode(), reporters_);
        header_ = makeHeader(context.scene);
        file_.write(header_);
    }
    Phase getPhase() const override { return Phase::Output; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (atEnd_) {
            // Keep the values of the latest sample; finish() writes them.
            takeSnapshot(sample, state);
        } else if (sample.index % component_.every.get() == 0) {
            takeSnapshot(sample, state);
            file_.write(formatSnapshot());
        }
    }

    // at="end": the file's last sample; at="every": <stem>_last_good<ext>, the same format.
    std::vector<std::string> writeLastGoodState(const SampleInfo& sample, const SimTK::State& state) override {
        takeSnapshot(sample, state);
        if (atEnd_) {
            hasSnapshot_ = false;
            file_.write(formatSnapshot());
            return {path_.string()};
        }
        std::filesystem::path path = path_;
        path.replace_filename(path_.stem().string() + "_last_good" + path_.extension().string());
        writeFileAtomically(component_, path, header_ + formatSnapshot());
        return {path.string()};
    }

    void finish(const SampleInfo&, const SimTK::State&) override {
        if (atEnd_ && hasSnapshot_) {
            hasSnapshot_ = false;
            file_.write(formatSnapshot());
        }
        file_.close();
    }

private:
    std::string makeHeader(const Scene& scene) const {
        if (body_) return atEnd_ ? "node,x,y,z,ux,uy,uz\n" : "sample,time,node,x,y,z,ux,uy,uz\n";
        return makeRigidBodyHeader(scene, reporters_, component_.energy.get());
    }

    // The raw numbers of one sample: the rigid-body row, or the soft body's positions x (3n).
    void takeSnapshot(const SampleInfo& sample, const SimTK::State& state) {
        sample_ = sample;
        hasSnapshot_ = true;
        values_.clear();
        if (body_) {
            const Eigen::VectorXd& x = body_->getState(state).x;
            values_.assign(x.data(), x.data() + x.size());
            return;
        }
        appendRigidBodyValues(system_, reporters_, component_.energy.get(), state, values_);
    }

    // The rows of the snapshot, each made by the one row writer below.
    const std::string& formatSnapshot() {
        text_.clear();
        if (!body_) {
            appendRow(values_.data(), values_.size());
            return text_;
        }
        const Eigen::VectorXd& rest = body_->getRestPositions();
        for (int i = 0; i < body_->getNodeCount(); ++i) {
            double row[9];
            size_t n = 0;
            if (!atEnd_) {
                row[n++] = static_cast<double>(sample_.index);
                row[n++] = sample_.time;
            }
            row[n++] = i;
            for (int a = 0; a < 3; ++a) row[n++] = values_[3 * i + a];
            for (int a = 0; a < 3; ++a) row[n++] = values_[3 * i + a] - rest[3 * i + a];
            appendRow(row, n);
        }
        return text_;
    }

    void appendRow(const double* values, size_t count) { appendCsvRow(text_, values, count); }

    const WriteState& component_;
    const SystemBuilder& system_;
    const MechanicalObject* body_;
    const bool atEnd_;
    const std::filesystem::path path_;
    OutputFile file_;
    std::string header_;
    std::vector<const Component*> reporters_;
    SampleInfo sample_;
    bool hasSnapshot_ = false;
    std::vector<double> values_;
    std::string text_;
};

}  // namespace

std::unique_ptr<SampleTask> WriteState::makeSampleTask(const RunContext& context) const {
    return std::make_unique<WriteStateTask>(*this, context);
}

}  // namespace soro
