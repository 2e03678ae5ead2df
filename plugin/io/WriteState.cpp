#include "io/WriteState.h"

#include "core/Sample.h"
#include "core/Scene.h"
#include "core/StateReporter.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

namespace soro {

namespace {

void collectReporters(const Node& node, std::vector<const Component*>& out) {
    for (const auto& c : node.getComponents())
        if (dynamic_cast<const StateReporter*>(c.get())) out.push_back(c.get());
    for (const auto& n : node.getChildren()) collectReporters(*n, out);
}

class WriteStateTask : public SampleTask {
public:
    WriteStateTask(const WriteState& component, const RunContext& context)
        : component_(component), system_(context.scene.getSystem()) {
        collectReporters(*component.getNode(), reporters_);
        std::filesystem::path path = component.filename.get();
        if (path.is_relative()) path = std::filesystem::path(context.outputDirectory) / path;
        if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
        file_ = std::fopen(path.string().c_str(), "w");
        if (!file_)
            throw std::runtime_error(component.describe() + ": cannot write '" + path.string() + "': " + std::strerror(errno));
        writeHeader(context.scene);
    }
    ~WriteStateTask() override {
        if (file_) std::fclose(file_);
    }
    Phase getPhase() const override { return Phase::Output; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (sample.index % component_.every.get() != 0) return;
        values_.clear();
        values_.push_back(state.getTime());
        for (const Component* c : reporters_)
            dynamic_cast<const StateReporter*>(c)->appendColumnValues(system_, state, values_);
        if (component_.energy.get()) {
            const SimTK::MultibodySystem& system = system_.getSystem();
            system.realize(state, SimTK::Stage::Dynamics);
            double kinetic = system.calcKineticEnergy(state), potential = system.calcPotentialEnergy(state);
            values_.insert(values_.end(), {kinetic, potential, kinetic + potential});
        }
        // One row, formatted whole, written in one call and flushed: a row is never cut.
        row_.clear();
        char number[32];
        for (size_t i = 0; i < values_.size(); ++i) {
            std::snprintf(number, sizeof number, "%s%.17g", i ? "," : "", values_[i]);
            row_ += number;
        }
        row_ += "\n";
        write(row_);
    }

    void finish(const SampleInfo&, const SimTK::State&) override {
        if (file_ && std::fclose(file_) != 0) {
            file_ = nullptr;
            throw std::runtime_error(component_.describe() + ": error closing the output file");
        }
        file_ = nullptr;
    }

private:
    void writeHeader(const Scene& scene) {
        // Component names, or paths where a name occurs twice in the scene.
        std::map<std::string, int> uses;
        for (const Component* c : scene.getComponents()) ++uses[c->getName()];
        std::string header = "time";
        for (const Component* c : reporters_) {
            std::string prefix = uses[c->getName()] > 1 ? c->getPath().substr(1) : c->getName();
            for (const auto& column : dynamic_cast<const StateReporter*>(c)->getColumnNames()) header += "," + prefix + "." + column;
        }
        if (component_.energy.get()) header += ",energy.kinetic,energy.potential,energy.total";
        write(header + "\n");
    }

    void write(const std::string& text) {
        if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0)
            throw std::runtime_error(component_.describe() + ": write error: " + std::strerror(errno));
    }

    const WriteState& component_;
    const SystemBuilder& system_;
    std::vector<const Component*> reporters_;
    std::FILE* file_ = nullptr;
    std::vector<double> values_;
    std::string row_;
};

}  // namespace

std::unique_ptr<SampleTask> WriteState::makeSampleTask(const RunContext& context) const {
    return std::make_unique<WriteStateTask>(*this, context);
}

}  // namespace soro
