#include "solver/Simulation.h"

#include "core/CopyOnWrite.h"
#include "io/LastGoodState.h"
#include "solver/MultibodyIntegrator.h"
#include "solver/SoftBodySolver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

namespace soro {

namespace {

std::unique_ptr<SimTK::Integrator> makeIntegrator(const Scene& scene) {
    const MultibodyIntegrator* settings = nullptr;
    for (Component* c : scene.getComponents())
        if (auto* s = dynamic_cast<const MultibodyIntegrator*>(c)) settings = s;
    const SimTK::MultibodySystem& system = scene.getSystem().getSystem();
    std::string method = settings ? settings->method.get() : "RungeKuttaMerson";
    std::unique_ptr<SimTK::Integrator> integrator;
    if (method == "RungeKuttaMerson") integrator = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    else if (method == "RungeKuttaFeldberg") integrator = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
    else if (method == "RungeKutta3") integrator = std::make_unique<SimTK::RungeKutta3Integrator>(system);
    else if (method == "SemiExplicitEuler2") integrator = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    else integrator = std::make_unique<SimTK::VerletIntegrator>(system);
    integrator->setAccuracy(settings ? settings->accuracy.get() : 1e-6);
    if (settings && settings->maxStepSize.get() > 0) integrator->setMaximumStepSize(settings->maxStepSize.get());
    return integrator;
}

}  // namespace

Simulation::Simulation(Scene& scene) : scene_(scene), state_(std::make_shared<SimTK::State>(scene.getInitialState())) {
    scene_.updSystem().updSampleEvent().setListener([this](SimTK::State& state, bool& shouldTerminate) {
        long index = std::lround(state.getTime() / scene_.getSamplePeriod());
        if (index <= lastSample_ || index > finalSample_) return;
        sample(state, index);
        if (options_.stopRequested && options_.stopRequested->load()) shouldTerminate = true;
    });
}

Simulation::~Simulation() {
    // A run in progress ends (its outputs closed) with its simulation.
    if (running_) {
        try {
            end();
        } catch (const std::exception&) {
        }
    }
    scene_.updSystem().updSampleEvent().setListener(nullptr);
}

void Simulation::reset() {
    if (running_) end();
    assignUnshared(state_, scene_.getInitialState());
    lastGood_ = *state_;
    lastSample_ = -1;
}

SampleTask* Simulation::findTask(const Component& component) const {
    for (const auto& [owner, task] : taskOwners_)
        if (owner == &component) return task;
    return nullptr;
}

void Simulation::setState(const SimTK::State& state) {
    assignUnshared(state_, state);
    lastGood_ = *state_;
    lastSample_ = std::lround(state_->getTime() / scene_.getSamplePeriod());
    if (running_) stepper_->initialize(*state_);  // a run in parts continues from it
}

void Simulation::sample(SimTK::State& state, long index) {
    SampleInfo info{index, state.getTime()};
    scene_.getSystem().getSystem().realize(state, SimTK::Stage::Velocity);
    for (auto& task : tasks_) task->atSample(info, state);
    // Completed: the last good state if a later sample fails (its variables copied into the
    // State kept for it: the soft bodies' x and v, the tensions, q and u; no cache).
    scene_.getSystem().copyVariables(state, lastGood_);
    lastSample_ = index;
    if (options_.progress) options_.progress(info, finalSample_);
}

std::string Simulation::writeLastGoodState(const RunOptions& options) {
    if (lastSample_ < 0) return "no sample was completed, so there is no last good state to write";
    const SampleInfo last{lastSample_, lastGood_.getTime()};
    const std::string when = "last good state (sample " + std::to_string(last.index) + ", t = " + formatValue(last.time) + " s)";
    std::vector<std::string> files;
    std::string problems;
    try {
        scene_.getSystem().getSystem().realize(lastGood_, SimTK::Stage::Velocity);
    } catch (const std::exception& e) {
        problems += std::string("; ") + e.what();
    }
    // Each output in its own format, else the fallback files.
    for (auto& task : tasks_) {
        try {
            for (std::string& file : task->writeLastGoodState(last, lastGood_)) files.push_back(std::move(file));
        } catch (const std::exception& e) {
            problems += std::string("; ") + e.what();
        }
    }
    if (files.empty()) {
        try {
            // The bodies of the soft-body solvers, with their tetrahedra.
            std::vector<FallbackSoftBody> softBodies;
            for (const Component* c : scene_.getComponents())
                if (auto* s = dynamic_cast<const SoftBodySolver*>(c)) softBodies.push_back({s, &s->getBody(), &s->getModel().tetrahedra});
            files = writeFallbackLastGoodState(scene_, lastGood_, last, options.outputDirectory, softBodies);
        } catch (const std::exception& e) {
            problems += std::string("; ") + e.what();
        }
    }
    std::string text;
    for (const std::string& f : files) text += (text.empty() ? "" : ", ") + f;
    if (files.empty()) return when + " not written" + (problems.empty() ? std::string(" (the scene has no state to write)") : problems);
    return when + " written to " + text + (problems.empty() ? std::string() : " (but" + problems.substr(1) + ")");
}

void Simulation::begin(const RunOptions& options) {
    if (running_) throw RuntimeError("a run of scene '" + scene_.getName() + "' is already in progress (end() it first)");
    options_ = options;
    firstSample_ = std::lround(state_->getTime() / scene_.getSamplePeriod());
    finalSample_ = firstSample_;

    // Fresh per-run tasks, in phase order (solvers, controllers, outputs).
    std::filesystem::create_directories(options_.outputDirectory);
    tasks_.clear();
    taskOwners_.clear();
    context_ = std::make_unique<RunContext>(RunContext{scene_, options_.outputDirectory,
                                                       [this](const Component& c) { return findTask(c); }, options_.quiet});
    for (Component* c : scene_.getComponents())
        if (auto task = c->makeSampleTask(*context_)) {
            taskOwners_.emplace_back(c, task.get());
            tasks_.push_back(std::move(task));
        }
    if (options_.extraTasks)
        for (auto& task : options_.extraTasks(*context_)) tasks_.push_back(std::move(task));
    std::stable_sort(tasks_.begin(), tasks_.end(),
                     [](const auto& a, const auto& b) { return a->getPhase() < b->getPhase(); });

    startTime_ = std::chrono::steady_clock::now();
    running_ = true;
    lastGood_ = *state_;
    try {
        if (options_.onStart) options_.onStart(*this);
        // The initial sample, then Simbody steps from sample to sample (advanceTo).
        if (lastSample_ < firstSample_) sample(updUnshared(state_), firstSample_);
        integrator_ = makeIntegrator(scene_);
        stepper_ = std::make_unique<SimTK::TimeStepper>(scene_.getSystem().getSystem(), *integrator_);
        stepper_->initialize(*state_);
    } catch (const std::exception& e) {
        fail(e);
    }
}

void Simulation::advanceTo(long target) {
    if (!running_) throw RuntimeError("no run of scene '" + scene_.getName() + "' is in progress (begin() one first)");
    if (target <= lastSample_) return;
    const double dt = scene_.getSamplePeriod();
    finalSample_ = target;
    try {
        const double finalTime = finalSample_ * dt;
        stepper_->stepTo(finalTime);
        assignUnshared(state_, stepper_->getState());
        // The event at the final time itself may be left to us: then the sample is taken on the
        // integrator's own state, which the next advanceTo continues from (as after an event).
        const bool stopped = options_.stopRequested && options_.stopRequested->load();
        if (!stopped && lastSample_ < finalSample_ && std::abs(state_->getTime() - finalTime) <= 1e-9 * std::max(1.0, finalTime)) {
            SimTK::State& advanced = integrator_->updAdvancedState();
            if (advanced.getTime() == state_->getTime()) {
                sample(advanced, finalSample_);
                integrator_->reinitialize(SimTK::Stage::Model, false);
                assignUnshared(state_, advanced);
            } else {  // an interpolated report: the sample on it, and the stepping restarts there
                sample(updUnshared(state_), finalSample_);
                stepper_->initialize(*state_);
            }
        }
    } catch (const std::exception& e) {
        fail(e);
    }
}

RunSummary Simulation::end() {
    if (!running_) throw RuntimeError("no run of scene '" + scene_.getName() + "' is in progress");
    RunSummary summary;
    summary.stopped = lastSample_ < finalSample_;
    summary.samples = lastSample_ - firstSample_;
    summary.simulatedTime = state_->getTime();
    running_ = false;
    stepper_.reset();
    integrator_.reset();
    const SampleInfo last{lastSample_, state_->getTime()};
    for (auto& task : tasks_) task->finish(last, *state_);
    summary.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - startTime_).count();
    return summary;
}

void Simulation::fail(const std::exception& e) {
    // Stopped at the failing sample: back to the last completed one, written, outputs closed.
    const double dt = scene_.getSamplePeriod();
    std::string message = "sample " + std::to_string(lastSample_ + 1) + " (t = " + formatValue((lastSample_ + 1) * dt) + " s): " + e.what();
    if (options_.writeLastGoodState) message += "; " + writeLastGoodState(options_);
    assignUnshared(state_, lastGood_);
    running_ = false;
    stepper_.reset();
    integrator_.reset();
    for (auto& task : tasks_) {
        try {
            task->finish(SampleInfo{lastSample_, state_->getTime()}, *state_);
        } catch (const std::exception& closing) {
            message += std::string("; while closing the outputs: ") + closing.what();
        }
    }
    throw RuntimeError(message);
}

RunSummary Simulation::run(const RunOptions& options) {
    const double dt = scene_.getSamplePeriod();
    const long first = std::lround(state_->getTime() / dt);
    long count = 0;
    if (options.samples) count = *options.samples;
    else if (options.duration) count = std::lround(*options.duration / dt);
    if (count < 0) throw RuntimeError("the number of samples must be >= 0");
    begin(options);
    advanceTo(first + count);
    return end();
}

}  // namespace soro
