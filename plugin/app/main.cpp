// The `soro` command: run, check and document scenes.
//   soro run SCENE [--duration T | --samples N] [--output DIR] [--set PATH=VALUE ...] [--quiet]
//   soro check SCENE
//   soro components [NAME] [--format text|markdown]
//   soro bench constraint SCENE [--samples N] [--solver PATH] [--set PATH=VALUE ...]   (per-phase cost of a sample)
//   soro bench control SCENE [--duration T | --samples N] [--set PATH=VALUE ...]         (cost of the control law)
//   soro sweep SWEEP [--jobs N] [--output DIR] [--resume] [--no-figures] [--quiet]   (design-variant sweeps; also under mpirun)
//   soro experiment paper [--output DIR] [--only cpc,opc,...] [--jobs N] [--set PATH=VALUE ...]   (Table I, Figures 3-5)
//   soro view OUTPUT_DIR [--stride N] [--page FILE]   (the browser viewer of a run recorded with soro run --view)
// Exit codes: 0 success, 2 scene or usage error, 1 runtime failure.
#include "PaperExperiment.h"
#include "ProgressBar.h"
#include "SweepCommand.h"
#include "constraint/ConstraintSolver.h"
#include "control/Controller.h"
#include "core/ComponentDocs.h"
#include "core/Scene.h"
#include "core/Version.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"
#include "solver/SoftBodySolver.h"
#include "view/Page.h"
#include "view/Recording.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace {

std::atomic<bool> gStopRequested{false};
volatile std::sig_atomic_t gStopSignal = 0;

// SIGINT / SIGTERM: the run stops at its next sample and closes its outputs; a second signal of
// the same kind ends the process at once (the default action, restored here).
void requestStop(int signal) {
    gStopSignal = signal;
    gStopRequested = true;
    std::signal(signal, SIG_DFL);
}

const char* signalName(int signal) { return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal"; }

struct CommonOptions {
    std::string scene;
    std::vector<std::string> sets;
    std::vector<std::string> pluginPaths;
};

soro::SceneOptions makeSceneOptions(const CommonOptions& common) {
    soro::SceneOptions options;
    options.pluginDirectories = common.pluginPaths;
    for (const auto& s : common.sets) {
        size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw soro::SceneError(soro::SourceLocation{"--set " + s, 0, 0}, "expected PATH=VALUE, e.g. Robot/hinge.axis=\"0 1 0\"");
        options.overrides.push_back({s.substr(0, eq), s.substr(eq + 1)});
    }
    return options;
}

void printDiagnostics(const soro::SceneError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.str() << "\n";
}

// Notes found while building (e.g. mesh cells dropped), unless quiet.
void printNotes(const soro::Scene& scene, bool quiet) {
    if (quiet) return;
    for (const auto& d : scene.getNotes()) std::cerr << d.str() << "\n";
}

// Runs; a failure is printed as "soro: error: ..." (after ending the progress bar's line) and
// returns false (exit code 1).
bool runReportingErrors(soro::Simulation& simulation, const soro::RunOptions& options, soro::RunSummary& summary,
                        soro::app::ProgressBar* bar = nullptr) {
    try {
        summary = simulation.run(options);
        if (bar) bar->close();
        return true;
    } catch (const std::exception& e) {
        if (bar) bar->close();
        std::cerr << "soro: error: " << e.what() << "\n";
        return false;
    }
}

// soro view: the page of a recorded run; prints where it is, its frames and size.
void printPage(const soro::view::PageSummary& page) {
    std::printf("viewer: %s (%ld frames%s, t = %.6g to %.6g s, %.1f MB): open it in a browser\n", page.pageFile.c_str(), page.frames,
                page.frames == page.recordedFrames ? "" : (" of " + std::to_string(page.recordedFrames)).c_str(), page.firstTime,
                page.lastTime, static_cast<double>(page.bytes) / 1e6);
}

// The viewer's scripts: beside the running soro (PREFIX/bin/soro, PREFIX/share/soro/viewer; in the
// build tree build/bin and build/share/soro/viewer the same way), else this build's copy.
std::string findViewerAssets() {
    std::error_code error;
    const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) {
        const std::filesystem::path beside = executable.parent_path() / SORO_VIEWER_ASSETS_FROM_BIN;
        if (std::filesystem::exists(beside / "viewer.js", error)) return beside.lexically_normal().string();
    }
    return SORO_VIEWER_ASSETS_DIR;
}

soro::view::PageOptions makePageOptions(const std::string& directory, long stride) {
    soro::view::PageOptions options;
    options.outputDirectory = directory;
    options.stride = stride;
    options.assetsDirectory = findViewerAssets();
    return options;
}

int runCommand(const CommonOptions& common, std::optional<double> duration, std::optional<long> samples,
               std::string output, bool quiet, bool view, long viewStride) {
    std::unique_ptr<soro::Scene> scene = soro::Scene::loadFile(common.scene, makeSceneOptions(common));
    printNotes(*scene, quiet);
    if (output.empty()) output = (std::filesystem::path("soro-out") / scene->getName()).string();
    soro::Simulation simulation(*scene);
    soro::RunOptions options;
    options.duration = duration;
    options.samples = samples;
    if (!duration && !samples) options.duration = 1.0;
    options.outputDirectory = output;
    options.stopRequested = &gStopRequested;
    options.quiet = quiet;
    soro::app::ProgressBar bar;
    const long first = 0;
    if (!quiet && isatty(STDERR_FILENO))
        options.progress = [&](const soro::SampleInfo& s, long last) { bar.update(s.index - first, last - first); };
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
    // --view: the viewer's recording (in OUTPUT/view/), then its page, also after a failure.
    std::unique_ptr<soro::ViewRecording> recording;
    if (view) {
        recording = std::make_unique<soro::ViewRecording>(*scene);
        options.extraTasks = [&](const soro::RunContext& context) {
            std::vector<std::unique_ptr<soro::SampleTask>> tasks;
            tasks.push_back(recording->makeTask(context));
            return tasks;
        };
    }
    auto writePage = [&] {
        if (!view) return true;
        try {
            printPage(soro::view::writeViewerPage(makePageOptions(output, viewStride)));
            return true;
        } catch (const std::exception& e) {
            std::cerr << "soro: error: viewer: " << e.what() << "\n";
            return false;
        }
    };

    soro::RunSummary summary;
    if (!runReportingErrors(simulation, options, summary, &bar)) {
        writePage();
        return 1;
    }
    if (!writePage()) return 1;
    if (!quiet) {
        std::printf("%s: %ld samples, %.6g s simulated, wall time %.3f s (%.3f ms per sample), outputs in %s\n",
                    scene->getName().c_str(), summary.samples, summary.simulatedTime, summary.wallSeconds,
                    summary.samples ? 1e3 * summary.wallSeconds / summary.samples : 0.0, output.c_str());
    }
    if (summary.stopped) {
        std::cerr << "soro: stopped by " << signalName(gStopSignal) << " at sample " << summary.samples << " (t = "
                  << soro::formatValue(summary.simulatedTime) << " s); outputs closed\n";
        return 1;
    }
    return 0;
}

// Mean, median, 95th percentile and largest of a list of figures.
struct Figures {
    double mean = 0, median = 0, p95 = 0, max = 0;
};
Figures summarize(std::vector<double> values) {
    Figures f;
    if (values.empty()) return f;
    std::sort(values.begin(), values.end());
    for (double v : values) f.mean += v;
    f.mean /= static_cast<double>(values.size());
    f.median = values[values.size() / 2];
    f.p95 = values[std::min(values.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(values.size())))];
    f.max = values.back();
    return f;
}

// soro bench constraint: runs the scene and prints the wall time of each phase of its
// ConstraintSolver's samples (ConstraintSpace::Timing), the factorizations, and with
// checkCompliance the difference of W_ea from the exact one.
int benchConstraintCommand(const CommonOptions& common, long samples, const std::string& perSample, const std::string& solverPath) {
    std::unique_ptr<soro::Scene> scene = soro::Scene::loadFile(common.scene, makeSceneOptions(common));
    std::vector<const soro::ConstraintSolver*> solvers;
    std::string paths;
    for (soro::Component* c : scene->getComponents())
        if (auto* s = dynamic_cast<const soro::ConstraintSolver*>(c)) {
            paths += (paths.empty() ? "" : ", ") + s->getPath();
            if (solverPath.empty() || s->getPath() == solverPath || s->getPath() == "/" + solverPath) solvers.push_back(s);
        }
    if (solvers.size() != 1) {
        std::cerr << "soro: error: " << common.scene << ": bench constraint needs one ConstraintSolver"
                  << (solverPath.empty() ? "" : " at --solver " + solverPath) << ", found " << solvers.size()
                  << (paths.empty() ? "" : " (the scene has " + paths + "; choose one with --solver PATH)") << "\n";
        return 2;
    }
    const soro::ConstraintSolver& solver = *solvers.front();
    soro::Simulation simulation(*scene);
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv(nullptr, std::fclose);
    if (!perSample.empty()) {
        csv.reset(std::fopen(perSample.c_str(), "w"));
        if (!csv) {
            std::cerr << "soro: error: cannot write " << perSample << "\n";
            return 2;
        }
        std::fprintf(csv.get(), "sample,time,free_motion_ms,rows_ms,factorization_ms,compliance_ms,actuation_ms,total_ms,refactored,W_ea_error,newton_iterations\n");
    }
    std::vector<double> freeMotion, rows, factorization, compliance, actuation, total, errors;
    long refactored = 0;
    soro::RunOptions options;
    options.samples = samples;
    options.outputDirectory = (std::filesystem::temp_directory_path() / "soro-bench").string();
    options.stopRequested = &gStopRequested;
    options.progress = [&](const soro::SampleInfo& s, long) {
        if (s.index == 0) return;
        auto* task = dynamic_cast<const soro::ConstraintSolverTask*>(simulation.findTask(solver));
        if (!task) return;
        const soro::ConstraintSpace& space = task->getConstraintSpace();
        if (space.sample != s.index) return;  // held at this sample (an observer sampled at a controller's period)
        freeMotion.push_back(space.timing.freeMotion);
        rows.push_back(space.timing.rows);
        factorization.push_back(space.timing.factorization);
        compliance.push_back(space.timing.compliance);
        actuation.push_back(space.timing.actuation);
        total.push_back(space.timing.total);
        if (space.refactored) ++refactored;
        if (!std::isnan(space.complianceError)) errors.push_back(space.complianceError);
        if (csv)
            std::fprintf(csv.get(), "%ld,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%d\n", s.index, s.time, space.timing.freeMotion,
                         space.timing.rows, space.timing.factorization, space.timing.compliance, space.timing.actuation,
                         space.timing.total, space.refactored ? 1 : 0, space.complianceError, space.newtonIterations);
    };
    std::signal(SIGINT, requestStop);
    soro::RunSummary summary;
    if (!runReportingErrors(simulation, options, summary)) return 1;
    const long n = static_cast<long>(total.size());
    const auto& body = solver.getSolver().getBody();
    std::printf("%s: %ld samples (dt %.6g s), %zu nodes, %zu actuators, %zu effectors; %s, refactorEvery=%d, "
                "refactorDisplacement=%.6g mm\n",
                common.scene.c_str(), n, scene->getSamplePeriod(), static_cast<size_t>(body.getRestPositions().size() / 3),
                solver.getActuators().size(), solver.getEffectors().size(), solver.getSolver().describe().c_str(),
                solver.refactorEvery.get(), solver.refactorDisplacement.get());
    std::printf("%-34s %9s %9s %9s %9s\n", "phase (ms per sample)", "mean", "median", "p95", "max");
    const std::pair<const char*, const std::vector<double>*> phases[] = {
        {"free motion (forces + step solve)", &freeMotion}, {"rows H_a, H_e", &rows},
        {"assembly + factorization of A", &factorization}, {"Y = A^-1 H_a^T, W_aa, W_ea", &compliance},
        {"actuation QP + correction", &actuation},         {"whole sample", &total}};
    for (const auto& [name, values] : phases) {
        Figures f = summarize(*values);
        std::printf("%-34s %9.3f %9.3f %9.3f %9.3f\n", name, f.mean, f.median, f.p95, f.max);
    }
    Figures whole = summarize(total);
    std::printf("factorizations: %ld of %ld samples; %.0f samples/s from the mean (run wall time %.3f s)\n", refactored, n,
                whole.mean > 0 ? 1e3 / whole.mean : 0.0, summary.wallSeconds);
    if (!errors.empty()) {
        Figures e = summarize(errors);
        std::printf("W_ea relative difference from the exact W_ea (checkCompliance): max %.3e, mean %.3e, over %zu samples\n",
                    e.max, e.mean, errors.size());
    }
    return summary.stopped ? 1 : 0;
}

// soro bench control: runs the scene and prints the wall time of its controller's law per control
// sample (ControlSample::lawMicroseconds): the cost of a control law, e.g. a Python law
// (PythonController) against the C++ one it transcribes on the same scene.
int benchControlCommand(const CommonOptions& common, std::optional<double> duration, std::optional<long> samples) {
    std::unique_ptr<soro::Scene> scene = soro::Scene::loadFile(common.scene, makeSceneOptions(common));
    std::vector<const soro::Controller*> controllers;
    for (soro::Component* c : scene->getComponents())
        if (auto* controller = dynamic_cast<const soro::Controller*>(c)) controllers.push_back(controller);
    if (controllers.size() != 1) {
        std::cerr << "soro: error: " << common.scene << ": bench control needs one controller, found " << controllers.size() << "\n";
        return 2;
    }
    const soro::Controller& controller = *controllers.front();
    soro::Simulation simulation(*scene);
    soro::RunOptions options;
    options.duration = duration;
    options.samples = samples;
    if (!duration && !samples) options.duration = 1.0;
    options.outputDirectory = (std::filesystem::temp_directory_path() / "soro-bench").string();
    options.stopRequested = &gStopRequested;
    options.quiet = true;
    std::vector<double> law;
    options.progress = [&](const soro::SampleInfo& s, long) {
        auto* task = dynamic_cast<const soro::ControllerTask*>(simulation.findTask(controller));
        if (task && !task->getHistory().empty() && task->getLast().sample == s.index) law.push_back(task->getLast().lawMicroseconds);
    };
    std::signal(SIGINT, requestStop);
    soro::RunSummary summary;
    if (!runReportingErrors(simulation, options, summary)) return 1;
    const Figures f = summarize(law);
    std::printf("%s: %s, %zu control samples (period %.6g s)\n", common.scene.c_str(), controller.describe().c_str(), law.size(),
                controller.getSamplingPeriod());
    std::printf("%-34s %9s %9s %9s %9s\n", "law (us per control sample)", "mean", "median", "p95", "max");
    std::printf("%-34s %9.2f %9.2f %9.2f %9.2f\n", "calcCommands", f.mean, f.median, f.p95, f.max);
    return summary.stopped ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"soro: soft-robot simulation and control with real-time FEM on Simbody (units: mm, kg, s)"};
    app.set_version_flag("--version", std::string("soro ") + SORO_VERSION_STRING);
    app.require_subcommand(1);

    CommonOptions common;
    auto addCommon = [&](CLI::App* sub) {
        sub->add_option("scene", common.scene, "Scene file (XML)")->required();
        sub->add_option("--set", common.sets, "Override an attribute before building: PATH=VALUE, e.g. Robot/hinge.axis=\"0 1 0\"");
        sub->add_option("--plugin-path", common.pluginPaths, "Directory searched for RequiredPlugin libraries without a path");
    };

    CLI::App* run = app.add_subcommand("run", "Run a scene and write its outputs");
    addCommon(run);
    double duration = 0;
    long samples = 0;
    std::string output;
    bool quiet = false;
    auto* durationOption = run->add_option("--duration", duration, "Simulated time in s (default 1)")->check(CLI::NonNegativeNumber);
    auto* samplesOption = run->add_option("--samples", samples, "Number of samples to run")->check(CLI::NonNegativeNumber);
    durationOption->excludes(samplesOption);
    run->add_option("--output", output, "Output directory (default soro-out/<scene name>)");
    run->add_flag("--quiet", quiet, "No progress bar and no summary");
    bool view = false;
    long viewStride = 1;
    run->add_flag("--view", view, "Also record the run for the browser viewer and write OUTPUT/view.html (docs/viewer.md)");
    run->add_option("--view-stride", viewStride, "With --view: keep every N-th frame on the page (default 1)")->check(CLI::PositiveNumber);

    CLI::App* viewCommand = app.add_subcommand("view", "Write the browser viewer (one HTML file) of a run recorded with soro run --view");
    std::string viewDirectory, viewPage;
    long viewCommandStride = 1;
    viewCommand->add_option("output_dir", viewDirectory, "The run's output directory (holding view/recording.json)")->required();
    viewCommand->add_option("--stride", viewCommandStride, "Keep every N-th frame (and the last; default 1)")->check(CLI::PositiveNumber);
    viewCommand->add_option("--page", viewPage, "The HTML file to write (default OUTPUT_DIR/view.html)");

    CLI::App* check = app.add_subcommand("check", "Load and validate a scene; print every diagnostic");
    addCommon(check);

    CLI::App* components = app.add_subcommand("components", "List registered components with their attributes");
    std::string componentName, format = "text";
    components->add_option("name", componentName, "Only this component");
    components->add_option("--format", format, "text or markdown")->check(CLI::IsMember({"text", "markdown"}));
    components->add_option("--plugin-path", common.pluginPaths, "unused; plugins are listed by scenes that load them");

    CLI::App* bench = app.add_subcommand("bench", "Benchmarks of scenes");
    bench->require_subcommand(1);
    CLI::App* benchControl =
        bench->add_subcommand("control", "Cost of the controller's law per control sample (us), run on a scene");
    addCommon(benchControl);
    std::optional<double> benchControlDuration;
    std::optional<long> benchControlSamples;
    benchControl->add_option("--duration", benchControlDuration, "Simulated time (s; default 1 s)")->check(CLI::PositiveNumber);
    benchControl->add_option("--samples", benchControlSamples, "Samples to run instead of a duration")->check(CLI::PositiveNumber);
    CLI::App* benchConstraint =
        bench->add_subcommand("constraint", "Cost of each phase of the ConstraintSolver's samples (ms), run on a scene");
    addCommon(benchConstraint);
    long benchSamples = 200;
    benchConstraint->add_option("--samples", benchSamples, "Samples to run (default 200)")->check(CLI::PositiveNumber);
    std::string benchPerSample;
    benchConstraint->add_option("--per-sample", benchPerSample, "Also write every sample's figures to this CSV file");
    std::string benchSolver;
    benchConstraint->add_option("--solver", benchSolver, "Path of the ConstraintSolver measured, e.g. /Plant/constraints (needed when the scene has several)");

    CLI::App* experiment = app.add_subcommand("experiment", "Reproduce a paper's experiments");
    experiment->require_subcommand(1);
    CLI::App* paper = experiment->add_subcommand(
        "paper", "The six experiments of Zhang et al. 2016 (Table I, Figures 3-5) on the Diamond robot: scenes/paper/*.xml");
    soro::app::ExperimentOptions experimentOptions;
    experimentOptions.scenesDirectory = SORO_SCENES_DIR;
    experimentOptions.plotScript = SORO_PLOT_PAPER_SCRIPT;
    bool paperViews = true;  // the viewer's scripts are looked for only when the command runs
    paper->add_option("--output", experimentOptions.outputDirectory, "Output directory (default soro-out/paper)");
    paper->add_option("--only", experimentOptions.only, "Experiments to run (default all): cpc opc cpcd opcd ctc otc acpc aopc acpcd aopcd")->delimiter(',');
    paper->add_option("--jobs", experimentOptions.jobs, "Experiments run at once, one thread each (default 1)")->check(CLI::PositiveNumber);
    paper->add_option("--scenes", experimentOptions.scenesDirectory, "Folder holding paper/*.xml (default: this build's scenes/)");
    std::vector<std::string> experimentSets;
    paper->add_option("--set", experimentSets, "Override an attribute in every experiment, e.g. Plant/fem.youngModulus=126");
    paper->add_flag("--no-figures", [&](std::int64_t) { experimentOptions.plotScript.clear(); }, "Do not make the PNG figures");
    paper->add_flag("--quiet", experimentOptions.quiet, "No line per experiment");
    paper->add_flag("--no-view", [&](std::int64_t) { paperViews = false; }, "Do not record the runs nor write their viewer pages");

    CLI::App* sweep = app.add_subcommand("sweep", "Run a design-variant sweep (docs/sweeps.md); under mpirun the variants are spread over the ranks");
    soro::app::SweepCommandOptions sweepOptions;
    sweepOptions.plotScript = SORO_PLOT_SWEEP_SCRIPT;
    sweep->add_option("sweep", sweepOptions.sweepFile, "Sweep file (XML)")->required();
    sweep->add_option("--jobs", sweepOptions.jobs, "Worker threads (per MPI rank), each with its own scenes (default 1)")->check(CLI::PositiveNumber);
    sweep->add_option("--output", sweepOptions.outputDirectory, "Results directory (default soro-out/<sweep name>)");
    sweep->add_flag("--resume", sweepOptions.resume, "Continue the sweep recorded in the output directory: skip the variants already there");
    sweep->add_flag("--no-figures", [&](std::int64_t) { sweepOptions.plotScript.clear(); }, "Do not make the PNG figures");
    sweep->add_flag("--quiet", sweepOptions.quiet, "No progress bar");
    sweep->add_option("--plugin-path", common.pluginPaths, "Directory searched for RequiredPlugin libraries without a path");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    try {
        if (*run) {
            std::optional<double> d = *durationOption ? std::optional<double>(duration) : std::nullopt;
            std::optional<long> n = *samplesOption ? std::optional<long>(samples) : std::nullopt;
            return runCommand(common, d, n, output, quiet, view, viewStride);
        }
        if (*viewCommand) {
            soro::view::PageOptions pageOptions = makePageOptions(viewDirectory, viewCommandStride);
            pageOptions.pageFile = viewPage;
            try {
                printPage(soro::view::writeViewerPage(pageOptions));
            } catch (const std::runtime_error& e) {
                std::cerr << "soro: error: view: " << e.what() << "\n";
                return 2;
            }
            return 0;
        }
        if (*check) {
            auto scene = soro::Scene::loadFile(common.scene, makeSceneOptions(common));
            printNotes(*scene, false);
            std::printf("%s: ok (%zu components)\n", common.scene.c_str(), scene->getComponents().size());
            return 0;
        }
        if (*paper) {
            CommonOptions sets;
            sets.sets = experimentSets;
            experimentOptions.scene = makeSceneOptions(sets);
            if (paperViews) experimentOptions.viewerAssets = findViewerAssets();
            return soro::app::runPaperExperiments(experimentOptions);
        }
        if (*sweep) {
            sweepOptions.scene.pluginDirectories = common.pluginPaths;
            sweepOptions.stop = &gStopRequested;
            std::signal(SIGINT, requestStop);
            std::signal(SIGTERM, requestStop);
            return soro::app::runSweepCommand(sweepOptions);
        }
        if (*benchConstraint) return benchConstraintCommand(common, benchSamples, benchPerSample, benchSolver);
        if (*benchControl) return benchControlCommand(common, benchControlDuration, benchControlSamples);
        if (*components) {
            soro::Registry registry;
            soro::registerBuiltinComponents(registry);
            std::cout << soro::formatComponentReference(registry, format, componentName);
            return 0;
        }
    } catch (const soro::SceneError& e) {
        printDiagnostics(e);
        return 2;
    } catch (const std::invalid_argument& e) {
        std::cerr << "soro: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "soro: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
