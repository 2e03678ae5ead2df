// Running sweeps (soro sweep): threads and MPI ranks give the same results; a failing variant is a
// row with status failed and the sweep goes on; results are durable (a sweep killed at any moment
// and resumed has every variant exactly once); resuming another sweep's results is refused.
#include "../core/SceneTestUtil.h"
#include "SweepBeam.h"
#include "sweep/SweepResults.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <map>
#include <thread>

extern char** environ;

using namespace soro;
using namespace soro::sweep;
using namespace soro::test;

namespace {

// 6 x 2 = 12 variants of the beam: where the top cable's via point is, and the height of the
// bottom cable's pull point; the workspace and the closed loop.
const std::string kSweepBody = R"(    <Parameter name="via" values="30 40 50 60 70 80"/>
    <Parameter name="pull" min="1" max="2" count="2"/>
    <Set path="Beam/North/points.position" value="{via} 5 9  99 5 9"/>
    <Set path="Beam/Bottom/bottom.pullPoint" value="-10 5 {pull}"/>
    <Workspace samples="40" nearSingular="1e-12"/>
    <Accuracy controller="Beam/controller" targets="2" samples="30" tolerance="1e-5"/>
    <Rank metric="workspace_volume" order="max" top="3"/>
)";

std::filesystem::path writeRunSweep(const std::string& name, const std::string& body = kSweepBody) {
    const auto dir = freshDirectory(name);
    writeSweepBeamScene(dir);
    writeFile(dir / "sweep.xml", sweepXml("seed=\"5\"", body));
    return dir;
}

// The rows of results.csv by variant, without the seconds column.
std::map<int, std::vector<std::string>> readRows(const std::filesystem::path& csv) {
    std::map<int, std::vector<std::string>> rows;
    const auto table = parseCsv(readFile(csv));
    EXPECT_FALSE(table.empty());
    for (size_t r = 1; r < table.size(); ++r) {
        std::vector<std::string> row = table[r];
        row.pop_back();  // seconds
        const int variant = std::stoi(row[0]);
        EXPECT_EQ(rows.count(variant), 0u) << "variant " << variant << " twice in " << csv;
        rows[variant] = row;
    }
    return rows;
}

std::string soroCommand() { return std::string(SORO_BINARY_DIR) + "/bin/soro"; }

}  // namespace

TEST(SweepRun, OneAndTwoWorkersGiveTheSameResults) {
    const auto dir = writeRunSweep("sweep-threads");
    const std::string sweep = (dir / "sweep.xml").string();
    const CommandResult one = runSoro("sweep " + sweep + " --jobs 1 --output " + (dir / "one").string() + " --no-figures --quiet");
    ASSERT_EQ(one.exitCode, 0) << one.output;
    const CommandResult two = runSoro("sweep " + sweep + " --jobs 2 --output " + (dir / "two").string() + " --no-figures --quiet");
    ASSERT_EQ(two.exitCode, 0) << two.output;
    const auto a = readRows(dir / "one" / "results.csv"), b = readRows(dir / "two" / "results.csv");
    ASSERT_EQ(a.size(), 12u);
    EXPECT_EQ(a, b);
    for (const auto& [variant, row] : a) EXPECT_EQ(row[row.size() - 2], "ok") << variant << ": " << row.back();
    // The summary: counts, throughput, the best variants by the chosen metric.
    EXPECT_NE(two.output.find("12 of 12 variants recorded (12 ok, 0 failed)"), std::string::npos) << two.output;
    EXPECT_NE(two.output.find("on 2 workers"), std::string::npos) << two.output;
    EXPECT_NE(two.output.find("best 3 by workspace_volume (largest):"), std::string::npos) << two.output;
    // The JSON lines hold the same variants, once each.
    const std::string json = readFile(dir / "two" / "results.jsonl");
    EXPECT_EQ(std::count(json.begin(), json.end(), '\n'), 12);
}

TEST(SweepRun, TwoMpiRanksGiveTheSameResultsAsThreads) {
    if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun (openmpi-bin)";
    const auto dir = writeRunSweep("sweep-mpi");
    const std::string sweep = (dir / "sweep.xml").string();
    const CommandResult threads = runSoro("sweep " + sweep + " --jobs 2 --output " + (dir / "threads").string() + " --no-figures --quiet");
    ASSERT_EQ(threads.exitCode, 0) << threads.output;
    // Leak checking is off for the ranks in the checking build: OpenMPI's runtime keeps what it
    // allocates until exit, from components it unloads (no symbols to suppress); the sweep's own
    // memory is checked by the threaded runs.
    const std::string command = "ASAN_OPTIONS=detect_leaks=0 OMPI_MCA_plm_rsh_agent= mpirun -np 2 --oversubscribe --allow-run-as-root " + soroCommand() + " sweep " + sweep +
                                " --output " + (dir / "mpi").string() + " --no-figures --quiet 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    std::string output;
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
    ASSERT_EQ(pclose(pipe), 0) << output;
    EXPECT_NE(output.find("rank 1"), std::string::npos) << output;  // the memory of each rank
    EXPECT_EQ(readRows(dir / "threads" / "results.csv"), readRows(dir / "mpi" / "results.csv"));
}

TEST(SweepRun, AFailingVariantIsARowAndTheSweepGoesOn) {
    // newtonIterations = 1 cannot reach the Newton tolerance: variant 1 fails at its first draw
    // (sample 2; sample 1 is the rest, solved at once).
    const auto dir = writeRunSweep("sweep-failed", R"(    <Parameter name="iterations" path="Beam/constraints.newtonIterations" values="50 1"/>
    <Parameter name="pieces" path="Beam/constraints.continuationPieces" values="1"/>
    <Workspace samples="10"/>
)");
    const CommandResult r = runSoro("sweep " + (dir / "sweep.xml").string() + " --output " + (dir / "out").string() + " --no-figures --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto rows = readRows(dir / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows.at(0)[rows.at(0).size() - 2], "ok");
    EXPECT_EQ(rows.at(1)[rows.at(1).size() - 2], "failed");
    EXPECT_NE(rows.at(1).back().find("did not converge"), std::string::npos) << rows.at(1).back();
    EXPECT_NE(rows.at(1).back().find("sample 2 "), std::string::npos) << rows.at(1).back();
    EXPECT_NE(r.output.find("failed: variant 1:"), std::string::npos) << r.output;
}

TEST(SweepRun, KilledAndResumedEveryVariantExactlyOnce) {
    const auto dir = writeRunSweep("sweep-kill");
    const std::string sweep = (dir / "sweep.xml").string();
    const CommandResult whole = runSoro("sweep " + sweep + " --output " + (dir / "whole").string() + " --no-figures --quiet");
    ASSERT_EQ(whole.exitCode, 0) << whole.output;
    const auto expected = readRows(dir / "whole" / "results.csv");

    // Kill (SIGKILL: no chance to tidy up) once a few variants are recorded, then resume.
    const std::string out = (dir / "killed").string();
    const std::string csv = out + "/results.csv";
    std::vector<std::string> args{soroCommand(), "sweep", sweep, "--jobs", "2", "--output", out, "--no-figures", "--quiet"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    size_t rowsBefore = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        const std::string text = std::filesystem::exists(csv) ? readFile(csv) : "";
        rowsBefore = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
        if (rowsBefore >= 4) break;  // header + 3 variants
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before it was killed (" << rowsBefore << " lines)";
    const size_t recordedAtKill = parseCsv(readFile(csv)).size() - 1;
    EXPECT_LT(recordedAtKill, 12u);

    const CommandResult resumed = runSoro("sweep " + sweep + " --resume --jobs 2 --output " + out + " --no-figures --quiet");
    ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
    EXPECT_EQ(readRows(csv), expected);  // every variant once, the same values
    // results.jsonl: every variant once.
    std::map<int, int> seen;
    std::stringstream lines(readFile(out + "/results.jsonl"));
    std::string line;
    while (std::getline(lines, line)) ++seen[std::stoi(line.substr(line.find("\"variant\":") + 10))];
    ASSERT_EQ(seen.size(), 12u);
    for (const auto& [variant, count] : seen) EXPECT_EQ(count, 1) << variant;
}

TEST(SweepRun, ExistingResultsAreNeverOverwrittenOrMixed) {
    const auto dir = writeRunSweep("sweep-resume-checks", R"(    <Parameter name="via" values="40 60"/>
    <Set path="Beam/North/points.position" value="{via} 5 9  99 5 9"/>
)");
    const std::string sweep = (dir / "sweep.xml").string(), out = (dir / "out").string();
    ASSERT_EQ(runSoro("sweep " + sweep + " --output " + out + " --no-figures --quiet").exitCode, 0);
    CommandResult again = runSoro("sweep " + sweep + " --output " + out + " --no-figures --quiet");
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_NE(again.output.find("exists: pass --resume"), std::string::npos) << again.output;
    // Resuming with nothing left runs nothing.
    again = runSoro("sweep " + sweep + " --resume --output " + out + " --no-figures --quiet");
    EXPECT_EQ(again.exitCode, 0) << again.output;
    EXPECT_NE(again.output.find("this run: 0 variants"), std::string::npos) << again.output;
    // Another sweep (other levels) in the same directory: refused, nothing written.
    writeFile(sweep, sweepXml("seed=\"5\"", R"(    <Parameter name="via" values="45 60"/>
    <Set path="Beam/North/points.position" value="{via} 5 9  99 5 9"/>
)"));
    again = runSoro("sweep " + sweep + " --resume --output " + out + " --no-figures --quiet");
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_NE(again.output.find("variant 0 was recorded with other parameter values"), std::string::npos) << again.output;
    writeFile(sweep, sweepXml("seed=\"5\"", R"(    <Parameter name="via" values="40 60"/>
    <Set path="Beam/North/points.position" value="{via} 5 9  99 5 9"/>
    <Workspace samples="10"/>
)"));
    again = runSoro("sweep " + sweep + " --resume --output " + out + " --no-figures --quiet");
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_NE(again.output.find("its columns are not this sweep's"), std::string::npos) << again.output;
    EXPECT_EQ(readRows(out + "/results.csv").size(), 2u);
}

TEST(SweepResults, CsvQuotingRoundTripsAndACutRowIsDropped) {
    const std::vector<std::string> fields{"1", "a, b", "say \"hi\"", "two\nlines", ""};
    EXPECT_EQ(parseCsv(formatCsvRow(fields) + "\n"), std::vector<std::vector<std::string>>{fields});

    const auto dir = freshDirectory("sweep-results-cut");
    {
        SweepResults results(dir.string(), {"p"}, {"m"}, false);
        results.append({0, {"1"}, {0.5}, "ok", "", 1});
        results.append({1, {"2"}, {NAN}, "failed", "Newton, \"diverged\"", 2});
    }
    // A kill while writing variant 2: its JSON line whole, its CSV row cut.
    {
        std::ofstream json(dir / "results.jsonl", std::ios::app);
        json << "{\"variant\":2}\n";
        std::ofstream csv(dir / "results.csv", std::ios::app);
        csv << "2,3,0.";
    }
    SweepResults resumed(dir.string(), {"p"}, {"m"}, true);
    EXPECT_EQ(resumed.getRecorded(), (std::set<int>{0, 1}));
    const auto rows = SweepResults::readCsv(resumed.getCsvPath(), 1, 1);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1].message, "Newton, \"diverged\"");
    EXPECT_TRUE(std::isnan(rows[1].metrics[0]));
    const std::string json = readFile(dir / "results.jsonl");
    EXPECT_EQ(std::count(json.begin(), json.end(), '\n'), 2);
    EXPECT_EQ(json.find("\"variant\":2"), std::string::npos);
}
