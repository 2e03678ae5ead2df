#include "SweepCommand.h"

#include "ProgressBar.h"
#include "core/Diagnostics.h"
#include "sweep/SweepRunner.h"

#include <mpi.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>

namespace soro::app {

namespace fs = std::filesystem;
using namespace soro::sweep;

namespace {

// Peak resident memory of this process (VmHWM), MB.
double getPeakMemoryMB() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
    return 0;
}

std::string formatNumber(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return buffer;
}

// What rank 0 prepared: the variants still to run and the accuracy targets.
struct Prepared {
    std::unique_ptr<SweepPlan> plan;
    std::unique_ptr<SweepResults> results;
    std::vector<int> pending;
    std::vector<Eigen::VectorXd> targets;
    std::string directory;
};

// Writes each finished variant (from any worker thread, or from the MPI receive loop) and keeps
// the figures of the run: variants written, their summed busy time, the progress bar.
class Recorder {
public:
    Recorder(SweepResults& results, long total, bool quiet)
        : results_(results), total_(total), showProgress_(!quiet && isatty(STDERR_FILENO)) {}
    void operator()(const VariantResult& r) {
        std::lock_guard<std::mutex> lock(mutex_);
        results_.append(r);
        busy_ += r.seconds;
        ++written_;
        if (showProgress_) bar_.update(written_, total_);
    }
    long getWritten() const { return written_; }
    double getBusySeconds() const { return busy_; }

private:
    SweepResults& results_;
    const long total_;
    const bool showProgress_;
    std::mutex mutex_;
    ProgressBar bar_;
    long written_ = 0;
    double busy_ = 0;
};

// Reads the sweep, opens the results, checks a resumed sweep is the same sweep, validates the
// pending variants and computes the targets on the nominal design. Returns an exit code (0: go on).
int prepare(const SweepCommandOptions& options, Prepared& p, bool openResults) {
    try {
        p.plan = std::make_unique<SweepPlan>(options.sweepFile, options.scene);
    } catch (const SceneError& e) {
        for (const auto& d : e.diagnostics()) std::cerr << d.str() << "\n";
        return 2;
    }
    const SweepFile& sweep = p.plan->getSweep();
    p.directory = options.outputDirectory.empty() ? (fs::path("soro-out") / fs::path(options.sweepFile).stem()).string() : options.outputDirectory;
    if (!openResults) return 0;
    try {
        p.results = std::make_unique<SweepResults>(p.directory, p.plan->getParameterNames(), getMetricNames(sweep), options.resume);
    } catch (const std::exception& e) {
        std::cerr << "soro: error: " << e.what() << "\n";
        return 2;
    }
    for (const Variant& v : p.plan->getVariants()) {
        const std::vector<std::string>* recorded = p.results->findRecordedParameters(v.index);
        if (!recorded) {
            p.pending.push_back(v.index);
        } else if (*recorded != v.values) {
            std::cerr << "soro: error: " << p.results->getCsvPath() << ": variant " << v.index << " was recorded with other parameter values than "
                      << options.sweepFile << " gives now (" << p.plan->describe(v) << "): resume only the same sweep, or choose another --output\n";
            return 2;
        }
    }
    for (int recorded : p.results->getRecorded())
        if (recorded < 0 || recorded >= static_cast<int>(p.plan->getVariants().size())) {
            std::cerr << "soro: error: " << p.results->getCsvPath() << ": variant " << recorded << " is not a variant of " << options.sweepFile << "\n";
            return 2;
        }
    // Every pending variant builds and has what the metrics need, before any runs.
    try {
        p.plan->validate(p.pending);
        if (sweep.accuracy.enabled && !p.pending.empty()) {
            std::unique_ptr<Scene> nominal = p.plan->buildNominal();
            checkSceneForSweep(*nominal, sweep);
            if (!options.quiet) std::fprintf(stderr, "soro: sweep: the nominal design's workspace (accuracy targets)...\n");
            Evaluation e = evaluateDesign(*nominal, sweep, {}, options.stop);
            p.targets = chooseTargets(sweep, e);
            std::ofstream targets(fs::path(p.directory) / "targets.csv");
            targets << "target,x,y,z\n";
            for (size_t i = 0; i < p.targets.size(); ++i) {
                targets << i;
                for (Eigen::Index r = 0; r < p.targets[i].size(); ++r) targets << "," << formatNumber(p.targets[i][r]);
                targets << "\n";
            }
        }
    } catch (const SceneError& e) {
        for (const auto& d : e.diagnostics()) std::cerr << d.str() << "\n";
        return 2;
    } catch (const Interrupted&) {
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "soro: error: the nominal design (" << sweep.scene << "): " << e.what() << "\n";
        return 1;
    }
    return 0;
}

// The end of a sweep: counts, throughput, parallel efficiency, memory, the best variants, figures.
void summarize(const SweepCommandOptions& options, const Prepared& p, long ran, double busySeconds, double wallSeconds, int workers,
               const std::string& memory) {
    const SweepFile& sweep = p.plan->getSweep();
    const std::vector<std::string> metrics = getMetricNames(sweep);
    std::vector<VariantResult> rows = SweepResults::readCsv(p.results->getCsvPath(), sweep.parameters.size(), metrics.size());
    const long ok = std::count_if(rows.begin(), rows.end(), [](const VariantResult& r) { return r.status == "ok"; });
    std::printf("%s: %zu of %zu variants recorded (%ld ok, %ld failed); this run: %ld variants in %.1f s on %d workers, %.0f variants/hour, "
                "parallel efficiency %.3f (busy %.1f s / (%d x %.1f s)); peak memory %s; results in %s\n",
                options.sweepFile.c_str(), rows.size(), p.plan->getVariants().size(), ok, static_cast<long>(rows.size()) - ok, ran, wallSeconds,
                workers, wallSeconds > 0 ? 3600.0 * static_cast<double>(ran) / wallSeconds : 0.0,
                wallSeconds > 0 ? busySeconds / (workers * wallSeconds) : 0.0, busySeconds, workers, wallSeconds, memory.c_str(),
                p.results->getCsvPath().c_str());
    for (const VariantResult& r : rows)
        if (r.status != "ok") std::printf("  failed: variant %d: %s\n", r.variant, r.message.c_str());
    // The best variants by the chosen metric.
    if (!sweep.rank.metric.empty()) {
        auto it = std::find(metrics.begin(), metrics.end(), sweep.rank.metric);
        if (it == metrics.end()) {
            std::printf("  <Rank metric=\"%s\">: not a metric of this sweep\n", sweep.rank.metric.c_str());
        } else {
            const size_t column = static_cast<size_t>(it - metrics.begin());
            std::vector<const VariantResult*> ranked;
            for (const VariantResult& r : rows)
                if (r.status == "ok" && std::isfinite(r.metrics[column])) ranked.push_back(&r);
            std::stable_sort(ranked.begin(), ranked.end(), [&](const VariantResult* a, const VariantResult* b) {
                return sweep.rank.maximize ? a->metrics[column] > b->metrics[column] : a->metrics[column] < b->metrics[column];
            });
            std::printf("best %d by %s (%s):\n", std::min<int>(sweep.rank.top, static_cast<int>(ranked.size())), sweep.rank.metric.c_str(),
                        sweep.rank.maximize ? "largest" : "smallest");
            for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < sweep.rank.top; ++i) {
                std::string values;
                for (size_t j = 0; j < sweep.parameters.size(); ++j) values += (j ? ", " : "") + sweep.parameters[j].name + "=" + ranked[i]->parameters[j];
                std::printf("  %zu. variant %d (%s): %s %s\n", i + 1, ranked[i]->variant, values.c_str(), sweep.rank.metric.c_str(),
                            formatNumber(ranked[i]->metrics[column]).c_str());
            }
        }
    }
    // Figures (matplotlib).
    if (!options.plotScript.empty() && ok > 0) {
        std::string parameters, names;
        for (const Parameter& q : sweep.parameters) parameters += (parameters.empty() ? "" : ",") + q.name;
        for (const std::string& m : metrics) names += (names.empty() ? "" : ",") + m;
        std::string command = "/usr/bin/python3 '" + options.plotScript + "' '" + p.results->getCsvPath() + "' '" + p.directory +
                              "' --parameters " + parameters + " --metrics " + names;
        if (sweep.workspace.enabled) command += " --volume workspace_volume --condition cond_J";
        else command += " --volume manipulability --condition cond_J";
        if (options.quiet) command += " > /dev/null";
        if (std::system(command.c_str()) != 0) std::fprintf(stderr, "soro: warning: the figures were not made (%s)\n", command.c_str());
    }
}

// ---- MPI: variants spread over the ranks; rank 0 writes ----

constexpr int kTagResult = 1, kTagDone = 2;

std::string serialize(const VariantResult& r) {
    nlohmann::json j;
    j["variant"] = r.variant;
    j["parameters"] = r.parameters;
    nlohmann::json metrics = nlohmann::json::array();
    for (double v : r.metrics) metrics.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    j["metrics"] = metrics;
    j["status"] = r.status;
    j["message"] = r.message;
    j["seconds"] = r.seconds;
    return j.dump();
}

VariantResult deserialize(const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text);
    VariantResult r;
    r.variant = j["variant"].get<int>();
    r.parameters = j["parameters"].get<std::vector<std::string>>();
    for (const auto& v : j["metrics"]) r.metrics.push_back(v.is_null() ? std::nan("") : v.get<double>());
    r.status = j["status"].get<std::string>();
    r.message = j["message"].get<std::string>();
    r.seconds = j["seconds"].get<double>();
    return r;
}

void sendText(const std::string& text, int tag) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

// The next message from any rank. Polled with a short sleep: OpenMPI's blocking probe spins, and
// would take a core from this rank's own workers.
std::string receiveText(MPI_Status& status) {
    for (int arrived = 0;;) {
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
        if (arrived) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    int size = 0;
    MPI_Get_count(&status, MPI_CHAR, &size);
    std::string text(static_cast<size_t>(size), '\0');
    MPI_Recv(text.data(), size, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return text;
}

int runUnderMpi(const SweepCommandOptions& options) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);

    // Rank 0 prepares; the others read the sweep only. Then the verdict, the pending list and the
    // targets go to every rank.
    Prepared p;
    int code = prepare(options, p, rank == 0);
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (code != 0) {
        MPI_Finalize();
        return code;
    }
    int counts[3] = {static_cast<int>(p.pending.size()), static_cast<int>(p.targets.size()),
                     p.targets.empty() ? 0 : static_cast<int>(p.targets.front().size())};
    MPI_Bcast(counts, 3, MPI_INT, 0, MPI_COMM_WORLD);
    p.pending.resize(static_cast<size_t>(counts[0]));
    MPI_Bcast(p.pending.data(), counts[0], MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<double> flat(static_cast<size_t>(counts[1] * counts[2]));
    for (size_t i = 0; i < p.targets.size(); ++i)
        for (int r = 0; r < counts[2]; ++r) flat[i * counts[2] + r] = p.targets[i][r];
    MPI_Bcast(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    p.targets.assign(static_cast<size_t>(counts[1]), Eigen::VectorXd(counts[2]));
    for (int i = 0; i < counts[1]; ++i)
        for (int r = 0; r < counts[2]; ++r) p.targets[i][r] = flat[static_cast<size_t>(i * counts[2] + r)];

    const auto start = std::chrono::steady_clock::now();
    // This rank's share: every size-th pending variant.
    std::vector<int> mine;
    for (size_t i = static_cast<size_t>(rank); i < p.pending.size(); i += static_cast<size_t>(size)) mine.push_back(p.pending[i]);

    int exitCode = 0;
    if (rank != 0) {
        try {
            runVariants(*p.plan, mine, p.targets, options.jobs, [](const VariantResult& r) { sendText(serialize(r), kTagResult); }, options.stop);
        } catch (const std::exception& e) {
            std::cerr << "soro: error: rank " << rank << ": " << e.what() << "\n";
            exitCode = 1;
        }
        sendText(formatNumber(getPeakMemoryMB()), kTagDone);
    } else {
        // Rank 0: its share on worker threads, while this thread receives and writes.
        Recorder record(*p.results, static_cast<long>(p.pending.size()), options.quiet);
        std::exception_ptr localFailure;
        std::thread local([&] {
            try {
                runVariants(*p.plan, mine, p.targets, options.jobs, std::ref(record), options.stop);
            } catch (...) {
                localFailure = std::current_exception();
            }
        });
        std::vector<std::string> rankMemory(static_cast<size_t>(size));
        for (int done = 0; done < size - 1;) {
            MPI_Status status;
            const std::string text = receiveText(status);
            if (status.MPI_TAG == kTagDone) {
                rankMemory[static_cast<size_t>(status.MPI_SOURCE)] = text;
                ++done;
            } else {
                record(deserialize(text));
            }
        }
        local.join();
        if (localFailure) {
            try {
                std::rethrow_exception(localFailure);
            } catch (const std::exception& e) {
                std::cerr << "soro: error: " << e.what() << "\n";
                exitCode = 1;
            }
        }
        rankMemory[0] = formatNumber(getPeakMemoryMB());
        std::string memory;
        for (int r = 0; r < size; ++r) memory += (r ? ", " : "") + std::string("rank ") + std::to_string(r) + " " + rankMemory[static_cast<size_t>(r)] + " MB";
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        summarize(options, p, record.getWritten(), record.getBusySeconds(), wall, size * options.jobs, memory);
        if (options.stop && options.stop->load()) exitCode = 1;
    }
    MPI_Bcast(&exitCode, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return exitCode;
}

bool launchedByMpirun() {
    const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
    return size && std::atoi(size) > 1;
}

}  // namespace

int runSweepCommand(const SweepCommandOptions& options) {
    if (launchedByMpirun()) return runUnderMpi(options);
    Prepared p;
    if (int code = prepare(options, p, true)) return code;
    Recorder record(*p.results, static_cast<long>(p.pending.size()), options.quiet);
    const auto runStart = std::chrono::steady_clock::now();
    try {
        runVariants(*p.plan, p.pending, p.targets, options.jobs, std::ref(record), options.stop);
    } catch (const std::exception& e) {
        std::cerr << "soro: error: " << e.what() << "\n";
        return 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - runStart).count();
    summarize(options, p, record.getWritten(), record.getBusySeconds(), wall, std::max(1, std::min<int>(options.jobs, static_cast<int>(p.pending.size()))),
              formatNumber(getPeakMemoryMB()) + " MB (" + std::to_string(options.jobs) + " workers)");
    if (options.stop && options.stop->load()) {
        std::cerr << "soro: sweep stopped by a signal: " << record.getWritten() << " variants recorded in this run; run again with --resume\n";
        return 1;
    }
    return 0;
}

}  // namespace soro::app
