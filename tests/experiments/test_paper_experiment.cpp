// `soro experiment paper` on the Diamond robot (scenes/paper/, docs/control.md): the positioning
// pair against the acceptance of the control issue (closed loop at least 3x better than open loop
// in average error, below the paper's CPC 2.46 mm, below 3 sigma = 0.3 mm over the last 2 s), the
// outputs (table1.csv columns, one CSV row per control sample, figures), and determinism for a
// seed. The longer runs (other pairs, other plants) are in test_paper_experiment_long.cpp.
#include "ExperimentTestUtil.h"

using namespace soro::test;

TEST(PaperExperiment, PositioningPairMeetsTheAcceptance) {
    const auto dir = freshDirectory("paper-positioning");
    const CommandResult r = runSoro("experiment paper --only cpc,opc --jobs 2 --output " + dir.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::string header;
    readTable(dir / "table1.csv", &header);
    EXPECT_EQ(header, "experiment,mu,average_error_mm,final_error_mm,max_error_mm,saturated_samples");
    expectPairAccepted(dir, true);
    // 8 s of control at T = 30 ms: 267 control samples (t = 1.5 ... 9.48 s).
    EXPECT_EQ(meanAfter(dir / "cpc.csv", "error_norm", -1).second, 267);
    EXPECT_TRUE(std::filesystem::exists(dir / "table1.md"));
    // The viewer of each run beside the figures, one frame per control sample (docs/viewer.md).
    for (const char* name : {"cpc", "opc"}) {
        EXPECT_GT(std::filesystem::file_size(dir / (std::string(name) + ".html")), 1000000u) << name;
        EXPECT_NE(r.output.find("Viewer of " + std::string(name) + ": " + (dir / name).string() + ".html (318 frames, "), std::string::npos)
            << r.output;
    }
    if (std::filesystem::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0)
        EXPECT_TRUE(std::filesystem::exists(dir / "fig3_positioning.png")) << r.output;
}

TEST(PaperExperiment, SameSeedSameRun) {
    // The first 0.6 s of control, twice: identical CSVs (noise from the sensor's seed).
    const auto a = freshDirectory("paper-seed-a"), b = freshDirectory("paper-seed-b");
    const std::string scene = std::string(SORO_SOURCE_DIR) + "/scenes/paper/cpc.xml --duration 2.1 --quiet --output ";
    ASSERT_EQ(runSoro("run " + scene + a.string()).exitCode, 0);
    ASSERT_EQ(runSoro("run " + scene + b.string()).exitCode, 0);
    const std::string first = readFile(a / "cpc.csv");
    EXPECT_GT(std::count(first.begin(), first.end(), '\n'), 20);
    EXPECT_EQ(first, readFile(b / "cpc.csv"));
}

TEST(PaperExperiment, UnknownExperimentIsAUsageError) {
    const CommandResult r = runSoro("experiment paper --only cpc,xyz --output " + freshDirectory("paper-bad").string());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("unknown experiment 'xyz'"), std::string::npos) << r.output;
}
