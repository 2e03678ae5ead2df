#include "control/Controller.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "control/Goal.h"
#include "core/Scene.h"
#include "solver/StaticSolver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace soro {

// ---- Controller ----

namespace {

int countEffectorPoints(const ConstraintSolver& solver) {
    int points = 0;
    for (const PositionEffector* e : solver.getEffectors()) points += static_cast<int>(e->getSelectedPoints().size());
    return points;
}

}  // namespace

void Controller::init(Scene& scene) {
    solver_ = &findConstraintSolver(*this, solver, solver.get());
    if (sensor.get()) scene.requireInitialized(*sensor.get());
    if (plant.get()) scene.requireInitialized(*plant.get());
    if (AdaptiveObserver* a = estimator.get()) {
        scene.requireInitialized(*a);
        if (&a->getSolver() != solver_)
            fail(estimator, a->describe() + " corrects " + a->getSolver().describe() + ", but this controller's observer is " + solver_->describe());
        if (!sensor.get())
            fail(estimator, "an adaptive observer learns from measurements: set the controller's 'sensor' (without one the "
                            "measurement is the observer itself)");
    }
}

void Controller::addToSystem(SystemBuilder&) {
    checkConstraintSolver(*this, solver, *solver_);
    // A goal gives one position per effector point.
    if (const Goal* g = goal.get()) {
        const int points = countEffectorPoints(*solver_);
        if (g->getPointCount() != points)
            fail(goal, g->describe() + " gives " + std::to_string(g->getPointCount()) + " positions, but " + solver_->describe() + " has " +
                           std::to_string(points) + " effector points");
        // A start window lies before the first control sample, within the run.
        if (g->isRelativeToStart() && g->startWindow.get() > startTime.get() + 1e-9 * getNode()->getDt())
            fail(goal, g->describe() + " averages its origin over startWindow " + formatValue(g->startWindow.get()) +
                           " s, longer than the time before control starts (startTime " + formatValue(startTime.get()) + " s)");
    }
    // The sensor measures the observer's effector rows; the plant has the observer's cables.
    if (const EffectorSensor* s = sensor.get()) {
        const int rows = solver_->getEffectorRowCount();
        if (s->getRowCount() != rows)
            fail(sensor, s->describe() + " measures " + std::to_string(s->getRowCount()) + " effector rows, but " + solver_->describe() +
                             " (the observer) has " + std::to_string(rows));
    }
    if (const ActuatorDriver* p = plant.get()) {
        const int m = static_cast<int>(solver_->getActuators().size());
        if (p->getActuatorCount() != m)
            fail(plant, p->describe() + " drives " + std::to_string(p->getActuatorCount()) + " cables, but " + solver_->describe() +
                            " (the observer) has " + std::to_string(m) + " actuators");
    }
    // Control samples: every n = period / dt samples from the first one at or after startTime.
    const double dt = getNode()->getDt();
    stride_ = 1;
    if (period.get() > 0) {
        const double n = period.get() / dt;
        stride_ = std::lround(n);
        if (stride_ < 1 || std::abs(n - static_cast<double>(stride_)) > 1e-9 * n)
            fail(period, "the sampling period must be an integer multiple of the scene's dt (" + formatValue(dt) + " s), got " +
                             formatValue(period.get()) + " s");
        if (stride_ > 1 && !dynamic_cast<const StaticSolver*>(&solver_->getSolver()))
            fail(period, "a period longer than the scene's dt needs a quasi-static observer (StaticSolver): " + solver_->describe() +
                             " steps " + solver_->getSolver().describe() + " at every dt");
    }
    firstSample_ = static_cast<long>(std::ceil(startTime.get() / dt - 1e-9));
    // An origin="start" goal's window: the samples first - n ... first - 1 before the first control sample.
    const Goal* g = goal.get();
    goalRelativeToStart_ = g && g->isRelativeToStart();  // origin, parsed once
    startWindowSamples_ = goalRelativeToStart_ ? std::lround(g->startWindow.get() / dt) : 0;
    // The actuators' limits, as the commands are clamped to them.
    limits_.clear();
    for (const Actuator* a : solver_->getActuators())
        limits_.push_back(a->getLimits());
}

std::unique_ptr<SampleTask> Controller::makeSampleTask(const RunContext& context) const {
    return std::make_unique<ControllerTask>(*this, context);
}

std::unique_ptr<MeasurementSource> Controller::makeMeasurementSource(const RunContext& context) const {
    if (const EffectorSensor* s = sensor.get()) return s->makeMeasurementSource(context);
    return std::make_unique<ObserverAsPlant>();
}

Eigen::VectorXd Controller::calcGoalRows(double time, const ConstraintSpace& space, const Eigen::VectorXd& startRows) const {
    const Goal* g = goal.get();
    if (!g) return space.effectorGoal;
    // Each effector's points in turn, through its used directions (as PositionEffector's rows).
    const std::vector<Vec3> positions = g->calcPositions(time);
    Eigen::VectorXd rows(space.deltaE.size());
    Eigen::Index row = 0;
    size_t point = 0;
    for (const PositionEffector* e : solver_->getEffectors()) {
        std::vector<Vec3> used;
        for (int j = 0; j < 3; ++j)
            if (e->useDirections.get()[j]) used.push_back(e->directions.get()[j].normalized());
        for (size_t k = 0; k < e->getSelectedPoints().size(); ++k, ++point)
            for (const Vec3& d : used) rows[row++] = d.dot(positions.at(point));
    }
    // Offsets from the start: the rows are linear in the positions, so y_d = y_0 + rows(p).
    if (goalRelativeToStart_) rows += startRows;
    return rows;
}

// ---- ControllerTask ----

namespace {

// A displacement target within the actuator's stroke and at most its variation from delta_a,k.
double clampDisplacement(double value, const ActuatorLimits& l, double deltaA) {
    value = std::clamp(value, l.minDisplacement, l.maxDisplacement);
    return std::clamp(value, deltaA - l.maxDisplacementVariation, deltaA + l.maxDisplacementVariation);
}

}  // namespace

ControllerTask::ControllerTask(const Controller& component, const RunContext& context)
    : component_(component),
      context_(context),
      law_(component.makeLaw()),
      measurement_(component.makeMeasurementSource(context)),
      plant_(component.plant.get() ? component.plant->makeCommandSink(context) : nullptr),
      estimator_(component.estimator.get() ? component.estimator->makeRun() : nullptr) {}

void ControllerTask::addToStart(const Eigen::VectorXd& rows) {
    if (startCount_++ == 0) startSum_ = rows;
    else startSum_ += rows;
}

void ControllerTask::atSample(const SampleInfo& sample, SimTK::State&) {
    if (!solverTask_) {
        solverTask_ = dynamic_cast<ConstraintSolverTask*>(context_.findTask(component_.getSolver()));
        if (!solverTask_) throw std::runtime_error(component_.describe() + ": " + component_.getSolver().describe() + " has no task in this run");
        if (estimator_) estimator_->begin(*solverTask_);
    }
    // Paused: no commands, and the observer solves at every sample (whoever drives it).
    if (paused_) {
        solverTask_->setHold(false);
        return;
    }
    // Between control samples the observer holds (it solves at the control samples only).
    solverTask_->setHold(!component_.isControlSample(sample.index + 1));
    const ConstraintSpace& space = solverTask_->getConstraintSpace();
    // The start window of an origin="start" goal: its samples before the first control sample.
    const long first = component_.getFirstSample();
    if (sample.index < first && sample.index >= first - component_.getStartWindowSamples()) addToStart(measurement_->measure(sample, space).rows);
    if (!component_.isControlSample(sample.index)) return;
    const std::vector<ActuatorLimits>& limits = component_.getLimits();
    const int m = static_cast<int>(limits.size());

    // Measurement and goal at t_k.
    ControlSample out;
    out.sample = sample.index;
    out.time = sample.time;
    const EffectorMeasurement measured = measurement_->measure(sample, space);
    if (measured.rows.size() != space.deltaE.size())
        throw std::runtime_error(component_.describe() + ": " + measurement_->describe() + " gave " + std::to_string(measured.rows.size()) +
                                 " effector rows, expected " + std::to_string(space.deltaE.size()));
    out.measured = measured.rows;
    if (startRows_.size() == 0) {
        addToStart(measured.rows);
        startRows_ = startSum_ / static_cast<double>(startCount_);
    }
    out.goal = goalOverride_ ? *goalOverride_ : component_.calcGoalRows(sample.time, space, startRows_);
    if (out.goal.size() != space.deltaE.size())
        throw std::runtime_error(component_.describe() + ": the run-time goal has " + std::to_string(out.goal.size()) +
                                 " rows, the effectors " + std::to_string(space.deltaE.size()));
    out.errorNorm = (out.measured - out.goal).norm();

    // The adaptive observer: the model corrected from y_k, for the next sample (the law below
    // uses the model of sample k).
    if (estimator_) out.estimate = estimator_->update(measured.rows, space, *solverTask_);

    // The law's commands for sample k+1.
    const ControlContext context{sample.index, sample.time, component_.getSamplingPeriod(), measured, out.goal, space, limits};
    out.commands.assign(m, ActuatorCommand{ActuatorCommand::Kind::HoldForce, 0});
    const auto lawStart = std::chrono::steady_clock::now();
    law_->calcCommands(context, out.commands);
    out.lawMicroseconds = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - lawStart).count();
    if (static_cast<int>(out.commands.size()) != m)
        throw std::runtime_error(component_.describe() + ": the law wrote " + std::to_string(out.commands.size()) + " commands for " +
                                 std::to_string(m) + " actuators");

    // Saturation: clamp each command to its actuator's limits, flag it.
    out.clamped.assign(m, false);
    for (int i = 0; i < m; ++i) {
        ActuatorCommand& c = out.commands[i];
        const ActuatorLimits& l = limits[i];
        if (c.kind != ActuatorCommand::Kind::HoldForce && !std::isfinite(c.value)) {
            const bool force = c.kind == ActuatorCommand::Kind::Force;
            throw std::runtime_error(component_.describe() + ": the control law returned a non-finite " + (force ? "force" : "displacement") +
                                     " command for " + space.actuators[i]->describe() + " (" + formatValue(c.value) + (force ? " mN" : " mm") +
                                     ")");
        }
        double value = c.value;
        if (c.kind == ActuatorCommand::Kind::Force) {
            value = std::clamp(value, l.minForce, l.maxForce);
        } else if (c.kind == ActuatorCommand::Kind::Displacement) {
            value = clampDisplacement(value, l, space.deltaA[i]);
        }
        if (value != c.value) {
            out.clamped[i] = true;
            c.value = value;
        }
        out.saturated = out.saturated || out.clamped[i] || (i < static_cast<int>(space.saturated.size()) && space.saturated[i]);
    }
    out.saturated = out.saturated || law_->wereCommandsLimited();

    // The same commands to the plant; servo drivers get displacement targets (Eq. 8 with the
    // observer's W_aa: delta_a,k + W_aa (lambda_cmd - lambda_k), HoldForce being dlambda = 0).
    if (plant_) {
        if (component_.plant->acceptsForces()) {
            out.plantCommands = out.commands;
        } else {
            Eigen::VectorXd dLambda = Eigen::VectorXd::Zero(m);
            for (int i = 0; i < m; ++i)
                if (out.commands[i].kind == ActuatorCommand::Kind::Force) dLambda[i] = out.commands[i].value - space.lambda[i];
            const Eigen::VectorXd predicted = space.deltaA + space.Waa * dLambda;
            out.plantCommands.resize(m);
            for (int i = 0; i < m; ++i) {
                if (out.commands[i].kind == ActuatorCommand::Kind::Displacement) {
                    out.plantCommands[i] = out.commands[i];
                    continue;
                }
                // With an adaptive observer the observer takes these targets too: within its
                // cables' displacement limits, so that robot and model move alike.
                double target = predicted[i];
                if (estimator_) {
                    const double clamped = clampDisplacement(target, limits[i], space.deltaA[i]);
                    if (clamped != target) {
                        out.clamped[i] = true;
                        out.saturated = true;
                    }
                    target = clamped;
                }
                out.plantCommands[i] = {ActuatorCommand::Kind::Displacement, target};
            }
        }
        plant_->send({sample.index, sample.time, out.plantCommands, space.deltaA});
    }
    // The observer: the commands, or with an adaptive observer and servos the servos' targets.
    const bool likeTheServos = estimator_ && plant_ && !component_.plant->acceptsForces();
    for (int i = 0; i < m; ++i) solverTask_->setCommand(i, likeTheServos ? out.plantCommands[i] : out.commands[i]);

    // Statistics.
    if (statistics_.samples == 0) statistics_.firstError = out.errorNorm;
    ++statistics_.samples;
    if (out.saturated) ++statistics_.saturatedSamples;
    statistics_.lastError = out.errorNorm;
    statistics_.maxError = std::max(statistics_.maxError, out.errorNorm);
    statistics_.sumError += out.errorNorm;
    history_.push_back(std::move(out));
}

void ControllerTask::finish(const SampleInfo&, const SimTK::State&) {
    if (statistics_.samples == 0 || context_.quiet) return;
    std::fprintf(stderr,
                 "soro: %s: %ld samples, error %.3g mm -> %.3g mm (mean %.3g, largest %.3g mm), %ld saturated samples; measurement: %s%s%s\n",
                 component_.describe().c_str(), statistics_.samples, statistics_.firstError, statistics_.lastError,
                 statistics_.sumError / static_cast<double>(statistics_.samples), statistics_.maxError, statistics_.saturatedSamples,
                 measurement_->describe().c_str(), plant_ ? "; commands to " : "", plant_ ? plant_->describe().c_str() : "");
}

}  // namespace soro
