// The `soro` command: run, check and document scenes.
//   soro run SCENE [--duration T | --samples N] [--output DIR] [--set PATH=VALUE ...] [--quiet]
//   soro check SCENE
//   soro components [NAME] [--format text|markdown]
// Exit codes: 0 success, 2 scene or usage error, 1 runtime failure.
#include "core/ComponentDocs.h"
#include "core/Scene.h"
#include "core/Version.h"
#include "solver/Simulation.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace {

std::atomic<bool> gStopRequested{false};

void requestStop(int) { gStopRequested = true; }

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

// "[#####.....]  45%  450/1000  ETA 3.2 s" on one terminal line.
class ProgressBar {
public:
    void update(long done, long total) {
        auto now = std::chrono::steady_clock::now();
        if (done < total && now - lastDraw_ < std::chrono::milliseconds(100)) return;
        lastDraw_ = now;
        double fraction = total > 0 ? static_cast<double>(done) / total : 1.0;
        double elapsed = std::chrono::duration<double>(now - start_).count();
        double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
        const int width = 30;
        int filled = static_cast<int>(fraction * width);
        std::fprintf(stderr, "\r[%s%s] %3d%%  %ld/%ld  ETA %.1f s ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), static_cast<int>(fraction * 100), done, total, eta);
        if (done >= total) std::fprintf(stderr, "\n");
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point lastDraw_{};
};

int runCommand(const CommonOptions& common, std::optional<double> duration, std::optional<long> samples,
               std::string output, bool quiet) {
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
    ProgressBar bar;
    const long first = 0;
    if (!quiet && isatty(STDERR_FILENO))
        options.progress = [&](const soro::SampleInfo& s, long last) { bar.update(s.index - first, last - first); };
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);

    soro::RunSummary summary;
    try {
        summary = simulation.run(options);
    } catch (const std::exception& e) {
        std::cerr << "soro: error: " << e.what() << "\n";
        return 1;
    }
    if (!quiet) {
        std::printf("%s: %ld samples, %.6g s simulated, wall time %.3f s (%.3f ms per sample), outputs in %s\n",
                    scene->getName().c_str(), summary.samples, summary.simulatedTime, summary.wallSeconds,
                    summary.samples ? 1e3 * summary.wallSeconds / summary.samples : 0.0, output.c_str());
    }
    if (summary.stopped) {
        std::cerr << "soro: stopped by a signal at t = " << summary.simulatedTime << " s; outputs closed\n";
        return 1;
    }
    return 0;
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

    CLI::App* check = app.add_subcommand("check", "Load and validate a scene; print every diagnostic");
    addCommon(check);

    CLI::App* components = app.add_subcommand("components", "List registered components with their attributes");
    std::string componentName, format = "text";
    components->add_option("name", componentName, "Only this component");
    components->add_option("--format", format, "text or markdown")->check(CLI::IsMember({"text", "markdown"}));
    components->add_option("--plugin-path", common.pluginPaths, "unused; plugins are listed by scenes that load them");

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
            return runCommand(common, d, n, output, quiet);
        }
        if (*check) {
            auto scene = soro::Scene::loadFile(common.scene, makeSceneOptions(common));
            printNotes(*scene, false);
            std::printf("%s: ok (%zu components)\n", common.scene.c_str(), scene->getComponents().size());
            return 0;
        }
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
