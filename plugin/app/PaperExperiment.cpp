#include "PaperExperiment.h"

#include "constraint/ConstraintSolver.h"
#include "control/Controller.h"
#include "control/ObserverController.h"
#include "io/WriteState.h"
#include "solver/Simulation.h"
#include "view/Page.h"
#include "view/Recording.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

namespace soro::app {

namespace {

// The six experiments of Table I, then soro's adaptive variants (the controller's model corrected
// online, control/AdaptiveObserver.h; no paper figure): scene, time of control (after the
// scene's controller startTime, while the robot settles), the paper's average error (mm, NaN: none).
struct Experiment {
    const char* name;
    double controlDuration;  // s: the paper's 8 s of positioning, one period 2 pi 5 s of tracking
    double paperAverage;     // mm, Table I
};
constexpr double kTrackingPeriod = 31.41592653589793;  // 2 pi 5 s
const Experiment kExperiments[] = {
    {"cpc", 8, 2.46},  {"opc", 8, 12.20}, {"cpcd", 8, 3.23}, {"opcd", 8, 15.84}, {"ctc", kTrackingPeriod, 1.94}, {"otc", kTrackingPeriod, 13.13},
    {"acpc", 8, NAN},  {"aopc", 8, NAN},  {"acpcd", 8, NAN}, {"aopcd", 8, NAN},
};
// The error below which a positioning run counts as arrived (mm, true error: 3 sigma of the
// sensor's noise on one axis).
constexpr double kArrived = 0.3;

// One control sample as recorded.
struct Row {
    double time = 0;
    Eigen::VectorXd measured, goal, truth, lambda, deltaA, servoDeltaA;
    double error = 0, trueError = 0;
    bool saturated = false;
    Eigen::VectorXd estimate;  // an adaptive observer's parameters after this sample (empty: none)
};

struct Outcome {
    std::string name, error;  // error: empty when it ran
    double mu = 0, average = 0, trueAverage = 0, final = 0, max = 0, lastTwoSeconds = 0, paperAverage = 0;
    long saturated = 0, samples = 0;
    long samplesToArrive = -1;  // control samples until the true error is below kArrived (-1: never)
    std::vector<std::string> parameterNames;  // an adaptive observer's (empty: none)
    Eigen::VectorXd finalEstimate;
    double wallSeconds = 0;
    std::string viewer;  // the viewer page's line, or why there is none
};

const ConstraintSolver* findSolver(const Scene& scene, const std::string& path) {
    return dynamic_cast<const ConstraintSolver*>(scene.findComponent(path));
}

// Runs one experiment and writes its CSV.
Outcome runOne(const Experiment& experiment, const ExperimentOptions& options) {
    Outcome out;
    out.name = experiment.name;
    out.paperAverage = experiment.paperAverage;
    try {
        const std::filesystem::path scenePath = std::filesystem::path(options.scenesDirectory) / "paper" / (out.name + ".xml");
        std::unique_ptr<Scene> scene = Scene::loadFile(scenePath.string(), options.scene);
        const auto* controller = dynamic_cast<const Controller*>(scene->findComponent("Control/controller"));
        const ConstraintSolver* observer = findSolver(*scene, "Observer/constraints");
        const ConstraintSolver* plant = findSolver(*scene, "Plant/constraints");
        if (!controller || !observer || !plant)
            throw std::runtime_error(scenePath.string() + ": expected Control/controller, Observer/constraints and Plant/constraints");
        if (const auto* o = dynamic_cast<const ObserverController*>(controller)) out.mu = o->mu.get();
        if (const AdaptiveObserver* a = controller->estimator.get()) out.parameterNames = a->getParameterNames();
        Simulation simulation(*scene);
        std::vector<Row> rows;
        RunOptions run;
        run.duration = controller->startTime.get() + experiment.controlDuration;
        run.outputDirectory = (std::filesystem::path(options.outputDirectory) / out.name).string();
        run.progress = [&](const SampleInfo& s, long) {
            if (!controller->isControlSample(s.index)) return;
            const auto* task = dynamic_cast<const ControllerTask*>(simulation.findTask(*controller));
            const auto* observerTask = dynamic_cast<const ConstraintSolverTask*>(simulation.findTask(*observer));
            const auto* plantTask = dynamic_cast<const ConstraintSolverTask*>(simulation.findTask(*plant));
            if (!task || task->getHistory().empty() || task->getLast().sample != s.index) return;
            const ControlSample& c = task->getLast();
            Row row;
            row.time = s.time;
            row.measured = c.measured;
            row.goal = c.goal;
            row.error = c.errorNorm;
            row.truth = plantTask->getConstraintSpace().deltaE;
            row.trueError = (row.truth - c.goal).norm();
            row.lambda = observerTask->getConstraintSpace().lambda;
            row.deltaA = observerTask->getConstraintSpace().deltaA;
            row.servoDeltaA = plantTask->getConstraintSpace().deltaA;
            row.saturated = c.saturated;
            if (c.estimate) row.estimate = c.estimate->theta;
            rows.push_back(std::move(row));
        };
        // The viewer's recording, in the run's directory; its page beside the figures.
        std::unique_ptr<ViewRecording> recording;
        if (!options.viewerAssets.empty()) {
            recording = std::make_unique<ViewRecording>(*scene);
            run.extraTasks = [&](const RunContext& context) {
                std::vector<std::unique_ptr<SampleTask>> tasks;
                tasks.push_back(recording->makeTask(context));
                return tasks;
            };
        }
        const RunSummary summary = simulation.run(run);
        out.wallSeconds = summary.wallSeconds;
        if (recording) {
            view::PageOptions page;
            page.outputDirectory = run.outputDirectory;
            page.pageFile = (std::filesystem::path(options.outputDirectory) / (out.name + ".html")).string();
            page.assetsDirectory = options.viewerAssets;
            // Every control sample at most (the controller's period, 3 samples), fewer for the long
            // tracking runs: at most about 400 frames, some 50 MB (two Diamonds, 6800 surface nodes).
            const long control = std::max(1L, controller->getSampleStride());
            const double controlSamples = (static_cast<double>(summary.samples) + 1) / static_cast<double>(control);
            page.stride = control * std::max(1L, static_cast<long>(std::ceil(controlSamples / 400.0)));
            try {
                const view::PageSummary written = view::writeViewerPage(page);
                char line[512];
                std::snprintf(line, sizeof line, "%s (%ld frames, %.1f MB)", written.pageFile.c_str(), written.frames,
                              static_cast<double>(written.bytes) / 1e6);
                out.viewer = line;
            } catch (const std::exception& e) {
                out.viewer = std::string("no viewer: ") + e.what();
            }
        }
        if (rows.empty()) throw std::runtime_error("no control sample recorded");

        // The CSV, one row per control sample.
        std::vector<std::string> cables;
        for (const Actuator* a : observer->getActuators()) cables.push_back(a->getName());
        std::string text = "time,control_time,measured_x,measured_y,measured_z,desired_x,desired_y,desired_z,error_norm,true_x,true_y,true_z,true_error_norm";
        for (const std::string& c : cables) text += "," + c + ".lambda," + c + ".delta_a," + c + ".servo_delta_a";
        text += ",saturated";
        for (const std::string& p : out.parameterNames) text += "," + p;
        text += "\n";
        const double start = rows.front().time;
        for (const Row& r : rows) {
            std::string line;
            appendNumber(line, r.time, '\0');
            appendNumber(line, r.time - start);
            for (int i = 0; i < 3; ++i) appendNumber(line, r.measured[i]);
            for (int i = 0; i < 3; ++i) appendNumber(line, r.goal[i]);
            appendNumber(line, r.error);
            for (int i = 0; i < 3; ++i) appendNumber(line, r.truth[i]);
            appendNumber(line, r.trueError);
            for (size_t i = 0; i < cables.size(); ++i) {
                const auto k = static_cast<Eigen::Index>(i);
                appendNumber(line, r.lambda[k]);
                appendNumber(line, r.deltaA[k]);
                appendNumber(line, r.servoDeltaA[k]);
            }
            line += r.saturated ? ",1" : ",0";
            for (Eigen::Index i = 0; i < r.estimate.size(); ++i) appendNumber(line, r.estimate[i]);
            text += line + "\n";
        }
        const std::filesystem::path csv = std::filesystem::path(options.outputDirectory) / (out.name + ".csv");
        std::ofstream file(csv);
        file << text;
        if (!file.flush()) throw std::runtime_error("cannot write " + csv.string());

        // Table I figures.
        const double end = rows.back().time;
        long lastCount = 0;
        for (const Row& r : rows) {
            out.average += r.error;
            out.trueAverage += r.trueError;
            out.max = std::max(out.max, r.error);
            if (r.saturated) ++out.saturated;
            if (r.time > end - 2.0 + 1e-9) {
                out.lastTwoSeconds += r.error;
                ++lastCount;
            }
        }
        out.samples = static_cast<long>(rows.size());
        out.average /= static_cast<double>(rows.size());
        out.trueAverage /= static_cast<double>(rows.size());
        out.lastTwoSeconds /= static_cast<double>(std::max(1L, lastCount));
        out.final = rows.back().error;
        for (size_t i = 0; i < rows.size() && out.samplesToArrive < 0; ++i)
            if (rows[i].trueError < kArrived) out.samplesToArrive = static_cast<long>(i);
        out.finalEstimate = rows.back().estimate;
    } catch (const SceneError& e) {
        std::string text;
        for (const auto& d : e.diagnostics()) text += (text.empty() ? "" : "; ") + d.str();
        out.error = text;
    } catch (const std::exception& e) {
        out.error = e.what();
    }
    return out;
}

std::string figure(double v, int digits = 3) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
    return buffer;
}

void writeTables(const std::vector<Outcome>& outcomes, const std::filesystem::path& dir) {
    std::ofstream csv(dir / "table1.csv");
    csv << "experiment,mu,average_error_mm,final_error_mm,max_error_mm,saturated_samples\n";
    for (const Outcome& o : outcomes) {
        if (!o.error.empty()) continue;
        std::string line = o.name;
        appendNumber(line, o.mu);
        appendNumber(line, o.average);
        appendNumber(line, o.final);
        appendNumber(line, o.max);
        csv << line << "," << o.saturated << "\n";
    }
    std::ofstream md(dir / "table1.md");
    md << "# Table I, measured (soro Diamond robot, scenes/paper)\n\n"
       << "Errors in mm over the control samples (T = 30 ms); measured = motion capture (sigma 0.1 mm), "
          "true = the plant's effector without noise.\n\n"
       << "| experiment | mu | average (measured) | average (true) | final | max | last 2 s (measured) | saturated samples | "
          "samples | samples to 0.3 mm (true) | paper's average | adaptive observer's final estimate |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Outcome& o : outcomes) {
        if (!o.error.empty()) {
            md << "| " << o.name << " | failed: " << o.error << " ||||||||\n";
            continue;
        }
        md << "| " << o.name << " | " << o.mu << " | " << figure(o.average) << " | " << figure(o.trueAverage) << " | " << figure(o.final) << " | "
           << figure(o.max) << " | " << figure(o.lastTwoSeconds) << " | " << o.saturated << " | " << o.samples << " | "
           << (o.samplesToArrive < 0 ? std::string("never") : std::to_string(o.samplesToArrive)) << " | "
           << (std::isnan(o.paperAverage) ? std::string("") : figure(o.paperAverage, 2)) << " | ";
        for (Eigen::Index i = 0; i < o.finalEstimate.size(); ++i)
        {
            const std::string& name = o.parameterNames[static_cast<size_t>(i)];
            md << (i ? ", " : "") << name << " " << figure(o.finalEstimate[i], name.rfind("stiffness_", 0) == 0 ? 3 : 1);  // scale; mN
        }
        md << " |\n";
    }
    md << "\nOpen loop / closed loop, average measured error:";
    const std::pair<const char*, const char*> pairs[] = {{"cpc", "opc"}, {"cpcd", "opcd"}, {"ctc", "otc"}, {"acpc", "aopc"}, {"acpcd", "aopcd"}};
    for (const auto& [closed, open] : pairs) {
        const Outcome *c = nullptr, *o = nullptr;
        for (const Outcome& x : outcomes)
            if (x.error.empty() && x.name == closed) c = &x;
            else if (x.error.empty() && x.name == open) o = &x;
        if (c && o) md << " " << open << "/" << closed << " = " << figure(o->average / c->average, 2) << ";";
    }
    md << "\n";
}

}  // namespace

int runPaperExperiments(const ExperimentOptions& options) {
    std::vector<const Experiment*> selected;
    for (const Experiment& e : kExperiments)
        if (options.only.empty() || std::find(options.only.begin(), options.only.end(), e.name) != options.only.end())
            selected.push_back(&e);
    for (const std::string& name : options.only)
        if (std::none_of(std::begin(kExperiments), std::end(kExperiments), [&](const Experiment& e) { return name == e.name; })) {
            std::string known;
            for (const Experiment& e : kExperiments) known += (known.empty() ? "" : ", ") + std::string(e.name);
            std::cerr << "soro: error: --only: unknown experiment '" << name << "' (" << known << ")\n";
            return 2;
        }
    std::filesystem::create_directories(options.outputDirectory);

    // A pool of `jobs` threads, each taking the next experiment (its own Scene).
    std::vector<Outcome> outcomes(selected.size());
    std::atomic<size_t> next{0};
    std::mutex printing;
    auto worker = [&] {
        for (size_t i = next++; i < selected.size(); i = next++) {
            outcomes[i] = runOne(*selected[i], options);
            if (options.quiet) continue;
            std::lock_guard<std::mutex> lock(printing);
            const Outcome& o = outcomes[i];
            if (o.error.empty())
                std::fprintf(stderr, "soro: experiment %s: average error %.3f mm%s, last 2 s %.3f mm, %ld saturated samples, %.0f s%s%s\n",
                             o.name.c_str(), o.average, std::isnan(o.paperAverage) ? "" : (" (paper " + figure(o.paperAverage, 2) + ")").c_str(),
                             o.lastTwoSeconds, o.saturated, o.wallSeconds,
                             o.viewer.empty() ? "" : "; viewer ", o.viewer.c_str());
            else
                std::fprintf(stderr, "soro: experiment %s failed: %s\n", o.name.c_str(), o.error.c_str());
        }
    };
    std::vector<std::thread> threads;
    for (int j = 0; j < std::max(1, std::min<int>(options.jobs, static_cast<int>(selected.size()))); ++j) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();

    const std::filesystem::path dir(options.outputDirectory);
    writeTables(outcomes, dir);
    bool failed = std::any_of(outcomes.begin(), outcomes.end(), [](const Outcome& o) { return !o.error.empty(); });
    if (!options.plotScript.empty()) {
        const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";  // Debian's, with python3-matplotlib
        const std::string command = python + " \"" + options.plotScript + "\" \"" + dir.string() + "\"";
        if (std::system(command.c_str()) != 0)
            std::cerr << "soro: note: no figures (" << command << " failed: python3 with matplotlib is needed); the CSVs and tables are written\n";
    }
    std::printf("Table I: %s and %s; per-experiment CSVs and figures in %s\n", (dir / "table1.csv").c_str(), (dir / "table1.md").c_str(),
                dir.c_str());
    for (const Outcome& o : outcomes)
        if (!o.viewer.empty()) std::printf("Viewer of %s: %s\n", o.name.c_str(), o.viewer.c_str());
    return failed ? 1 : 0;
}

}  // namespace soro::app
