#include "sweep/DesignMetrics.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "control/Controller.h"
#include "core/Diagnostics.h"
#include "mesh/ConvexHull.h"
#include "solver/Simulation.h"
#include "solver/StaticSolver.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

namespace soro::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* const kRestMetrics[] = {"sv_min_W_ea", "sv_max_W_ea", "cond_W_ea", "sv_min_J", "sv_max_J", "cond_J", "rank_J", "manipulability"};
const char* const kWorkspaceMetrics[] = {"workspace_volume", "extent_x", "extent_y", "extent_z", "near_singular_fraction", "max_tension"};
const char* const kAccuracyMetrics[] = {"converged_fraction", "samples_to_converge", "final_error_mean", "final_error_max", "saturated_samples"};

const ConstraintSolver* findSolver(const Scene& scene, const SweepFile& sweep, std::string& problem) {
    if (!sweep.solver.empty()) {
        auto* s = dynamic_cast<const ConstraintSolver*>(scene.findComponent(sweep.solver));
        if (!s) problem = "no ConstraintSolver at solver=\"" + sweep.solver + "\" in " + sweep.scene;
        return s;
    }
    std::vector<const ConstraintSolver*> found;
    std::string paths;
    for (Component* c : scene.getComponents())
        if (auto* s = dynamic_cast<const ConstraintSolver*>(c)) {
            found.push_back(s);
            paths += (paths.empty() ? "" : ", ") + s->getPath();
        }
    if (found.size() == 1) return found.front();
    problem = found.empty() ? sweep.scene + " has no ConstraintSolver"
                            : sweep.scene + " has " + std::to_string(found.size()) + " ConstraintSolvers (" + paths + "): name one with solver=\"...\"";
    return nullptr;
}

const ConstraintSolver& getSolver(const Scene& scene, const SweepFile& sweep) {
    std::string problem;
    const ConstraintSolver* s = findSolver(scene, sweep, problem);
    if (!s) throw SceneError(sweep.location, "<Sweep>: " + problem);
    return *s;
}

// The workspace draw interval of an actuator: [-maxNegativeDisp (0 if unlimited), maxPositiveDisp].
std::pair<double, double> getDrawRange(const Actuator& actuator) {
    const fem::ActuatorLimits limits = actuator.getLimits();
    return {std::isfinite(limits.minDisplacement) ? limits.minDisplacement : 0.0, limits.maxDisplacement};
}

// The largest change of any cable per workspace sample: <Workspace step>, at most the actuators'
// smallest maxDispVariation (the solver would clamp a larger one); infinite when neither is given.
double getWorkspaceStep(const ConstraintSolver& solver, const SweepFile& sweep) {
    double step = sweep.workspace.step > 0 ? sweep.workspace.step : std::numeric_limits<double>::infinity();
    for (const Actuator* cable : solver.getActuators()) step = std::min(step, cable->getLimits().maxDisplacementVariation);
    return step;
}

double product(const Eigen::VectorXd& v) {
    double p = 1;
    for (Eigen::Index i = 0; i < v.size(); ++i) p *= v[i];
    return v.size() ? p : 0.0;
}

}  // namespace

std::vector<std::string> getMetricNames(const SweepFile& sweep) {
    std::vector<std::string> names(std::begin(kRestMetrics), std::end(kRestMetrics));
    if (sweep.workspace.enabled) names.insert(names.end(), std::begin(kWorkspaceMetrics), std::end(kWorkspaceMetrics));
    if (sweep.accuracy.enabled) names.insert(names.end(), std::begin(kAccuracyMetrics), std::end(kAccuracyMetrics));
    return names;
}

void checkSceneForSweep(const Scene& scene, const SweepFile& sweep) {
    const ConstraintSolver& solver = getSolver(scene, sweep);
    if (!dynamic_cast<const StaticSolver*>(&solver.getSolver()))
        throw SceneError(sweep.location, "<Sweep>: " + solver.describe() + " drives " + solver.getSolver().describe() +
                                             "; the design metrics are quasi-static: use a StaticSolver");
    if (solver.getActuators().empty()) throw SceneError(sweep.location, "<Sweep>: " + solver.describe() + " has no actuators");
    if (solver.getEffectorRowCount() == 0) throw SceneError(sweep.location, "<Sweep>: " + solver.describe() + " has no PositionEffector");
    if (sweep.workspace.enabled)
        for (const Actuator* cable : solver.getActuators())
            if (!std::isfinite(cable->getLimits().maxDisplacement))
                throw SceneError(sweep.location, "<Workspace>: " + cable->describe() +
                                                     " has no maxPositiveDisp: the workspace samples draw each cable's shortening in "
                                                     "[-maxNegativeDisp, maxPositiveDisp] and need a finite range");
    if (sweep.accuracy.enabled) {
        const auto* controller = dynamic_cast<const Controller*>(scene.findComponent(sweep.accuracy.controller));
        if (!controller) throw SceneError(sweep.location, "<Accuracy>: no controller at '" + sweep.accuracy.controller + "' in " + sweep.scene);
        if (&controller->getSolver() != &solver)
            throw SceneError(sweep.location, "<Accuracy>: " + controller->describe() + " drives " + controller->getSolver().describe() +
                                                 ", not the sweep's " + solver.describe());
    }
}

Evaluation evaluateDesign(Scene& scene, const SweepFile& sweep, const std::vector<Eigen::VectorXd>& targets, const std::atomic<bool>* stop) {
    const ConstraintSolver& solver = getSolver(scene, sweep);
    const auto* controller = sweep.accuracy.enabled ? dynamic_cast<const Controller*>(scene.findComponent(sweep.accuracy.controller)) : nullptr;
    const int m = static_cast<int>(solver.getActuators().size());
    Evaluation out;
    out.metrics.assign(getMetricNames(sweep).size(), kNaN);
    size_t column = 0;
    auto put = [&](double value) { out.metrics[column++] = value; };
    auto stopped = [&] { return stop && stop->load(); };
    const std::string scratch = (std::filesystem::temp_directory_path() / "soro-sweep").string();

    // The workspace draws: the same for every variant (seeded by the sweep's seed). The solver
    // walks from one draw to the next in steps of at most `step` mm of any cable (one sample
    // each), the point being recorded at the draw itself.
    struct Step {
        Eigen::VectorXd command;
        bool record;
    };
    std::vector<Step> schedule;
    if (sweep.workspace.enabled) {
        const double step = getWorkspaceStep(solver, sweep);
        std::mt19937_64 random(sweep.seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        Eigen::VectorXd previous = Eigen::VectorXd::Zero(m);
        for (int k = 0; k < sweep.workspace.samples; ++k) {
            Eigen::VectorXd d(m);
            for (int i = 0; i < m; ++i) {
                auto [low, high] = getDrawRange(*solver.getActuators()[i]);
                d[i] = low + (high - low) * unit(random);
            }
            const double jump = (d - previous).cwiseAbs().maxCoeff();
            const int steps = std::isfinite(step) ? std::max(1, static_cast<int>(std::ceil(jump / step - 1e-9))) : 1;
            for (int j = 1; j <= steps; ++j) schedule.push_back({previous + (d - previous) * (static_cast<double>(j) / steps), j == steps});
            previous = d;
        }
    }

    // One run: sample 1 at rest (the initial commands), then the schedule, one step per sample.
    Simulation simulation(scene);
    ConstraintSolverTask* solverTask = nullptr;
    std::atomic<bool> halt{false};
    JacobianReport rest;
    long nearSingular = 0;
    double maxTension = 0;
    RunOptions run;
    run.samples = 1 + static_cast<long>(schedule.size());
    run.outputDirectory = scratch;
    run.writeLastGoodState = false;  // a failed variant is a row of the results, its state not kept
    run.quiet = true;
    run.stopRequested = &halt;
    run.onStart = [&](Simulation& s) {
        solverTask = dynamic_cast<ConstraintSolverTask*>(s.findTask(solver));
        if (controller)
            if (auto* c = dynamic_cast<ControllerTask*>(s.findTask(*controller))) c->setPaused(true);
    };
    run.progress = [&](const SampleInfo& sample, long) {
        if (stopped()) halt = true;
        if (sample.index == 0 || !solverTask) return;
        const ConstraintSpace& space = solverTask->getConstraintSpace();
        if (sample.index == 1) {
            rest = analyzeJacobian(space.Wea, space.Waa);
        } else if (schedule[static_cast<size_t>(sample.index) - 2].record) {
            out.workspacePoints.push_back(space.deltaE);
            const JacobianReport j = analyzeJacobian(space.Wea, space.Waa);
            if (j.Jac.smallest() < sweep.workspace.nearSingular) ++nearSingular;
            if (space.lambda.size()) maxTension = std::max(maxTension, space.lambda.maxCoeff());
        }
        const size_t next = static_cast<size_t>(sample.index) - 1;  // the step of sample index + 1
        if (next < schedule.size())
            for (int i = 0; i < m; ++i) solverTask->setCommand(i, {ActuatorCommand::Kind::Displacement, schedule[next].command[i]});
    };
    simulation.run(run);
    if (halt) throw Interrupted();

    put(rest.Wea.smallest());
    put(rest.Wea.largest());
    put(rest.Wea.condition);
    put(rest.Jac.smallest());
    put(rest.Jac.largest());
    put(rest.Jac.condition);
    put(rest.Jac.rank);
    put(product(rest.Jac.singularValues));

    if (sweep.workspace.enabled) {
        const Eigen::Index rows = out.workspacePoints.empty() ? 0 : out.workspacePoints.front().size();
        if (rows == 3) {
            std::vector<Eigen::Vector3d> points(out.workspacePoints.begin(), out.workspacePoints.end());
            const mesh::ConvexHull hull = mesh::calcConvexHull(points);
            put(hull.volume);
            if (!hull.note.empty()) out.note = "workspace hull: " + hull.note;
        } else {
            put(kNaN);
            out.note = "workspace volume: the effectors have " + std::to_string(rows) + " rows, not 3";
        }
        for (Eigen::Index r = 0; r < 3; ++r) {
            if (r >= rows) {
                put(kNaN);
                continue;
            }
            double low = std::numeric_limits<double>::infinity(), high = -low;
            for (const Eigen::VectorXd& p : out.workspacePoints) {
                low = std::min(low, p[r]);
                high = std::max(high, p[r]);
            }
            put(high - low);
        }
        put(static_cast<double>(nearSingular) / static_cast<double>(std::max<size_t>(1, out.workspacePoints.size())));
        put(maxTension);
    }

    // Accuracy: from rest to each target under the scene's controller.
    if (controller) {
        long reached = 0, saturated = 0;
        double samplesToReach = 0, sumFinal = 0, maxFinal = 0;
        for (const Eigen::VectorXd& target : targets) {
            simulation.reset();
            halt = false;
            ControllerTask* task = nullptr;
            long controlSamples = 0, reachedAt = -1;
            double error = kNaN;
            RunOptions control;
            control.samples = controller->getFirstSample() + controller->getSampleStride() * sweep.accuracy.samples;
            control.outputDirectory = scratch;
            control.writeLastGoodState = false;
            control.quiet = true;
            control.stopRequested = &halt;
            control.onStart = [&](Simulation& s) {
                task = dynamic_cast<ControllerTask*>(s.findTask(*controller));
                if (task) task->setGoal(target);
            };
            control.progress = [&](const SampleInfo& sample, long) {
                if (stopped()) halt = true;
                if (!task || task->getHistory().empty() || task->getLast().sample != sample.index) return;
                const ControlSample& c = task->getLast();
                ++controlSamples;
                error = c.errorNorm;
                if (c.saturated) ++saturated;
                if (error <= sweep.accuracy.tolerance) {
                    reachedAt = controlSamples;
                    halt = true;
                }
            };
            simulation.run(control);
            if (stopped()) throw Interrupted();
            if (reachedAt >= 0) {
                ++reached;
                samplesToReach += static_cast<double>(reachedAt);
            }
            sumFinal += error;
            maxFinal = std::max(maxFinal, error);
        }
        const double k = static_cast<double>(std::max<size_t>(1, targets.size()));
        put(static_cast<double>(reached) / k);
        put(reached ? samplesToReach / static_cast<double>(reached) : kNaN);
        put(sumFinal / k);
        put(maxFinal);
        put(static_cast<double>(saturated));
    }
    return out;
}

std::vector<Eigen::VectorXd> chooseTargets(const SweepFile& sweep, const Evaluation& nominal) {
    if (!sweep.accuracy.enabled) return {};
    std::vector<size_t> order(nominal.workspacePoints.size());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 random(sweep.seed + 1);
    std::shuffle(order.begin(), order.end(), random);
    std::vector<Eigen::VectorXd> targets;
    for (size_t i = 0; i < order.size() && static_cast<int>(targets.size()) < sweep.accuracy.targets; ++i)
        targets.push_back(nominal.workspacePoints[order[i]]);
    return targets;
}

}  // namespace soro::sweep
