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

// The adaptive observer (docs/control.md, "The adaptive observer") on the paper's plant (E + 15%,
// gravity, finer mesh, noise): the open loop on it (AOPC) at least 5x below today's OPC (12.2 mm,
// the fixed observer's, Table I), and its stiffness estimate over the last 2 s within 5% of the
// scale that best fits the plant, found independently by the sweep of the fixed observer's E.
TEST(PaperExperiment, AdaptiveOpenLoopMeetsTheAcceptance) {
    const auto dir = freshDirectory("paper-adaptive");
    const CommandResult r = runSoro("experiment paper --only aopc --no-figures --output " + dir.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto table = readTable(dir / "table1.csv");
    EXPECT_LT(table.at("aopc").at("average_error_mm"), 12.2 / 5);
    const auto [stiffness, rows] = meanAfter(dir / "aopc.csv", "stiffness_fem", 6.0);
    EXPECT_EQ(rows, 267);
    // Within 5% of the best fit of the fixed observer with the same weight, cables' zero and stroke,
    // its E swept: s = 0.86 (docs/control.md, "The best-fit stiffness").
    EXPECT_NEAR(stiffness, 0.86, 0.05 * 0.86);
    // The last 2 s within 3 sigma of the noise: the model became right.
    EXPECT_LT(meanAfter(dir / "aopc.csv", "error_norm", 6.0).first, 0.3);
}

// A parameter at its bound: the stiffness kept at 0.97 or above (its best fit being 0.86) is held
// there whenever the data push it below, flagged in the monitor's output at exactly those samples, and the open loop still ends within 1 mm of the goal
// (the effector load takes up what the stiffness cannot).
TEST(PaperExperiment, AdaptiveParameterAtItsBoundIsFlaggedAndTheLoopWorks) {
    const auto dir = freshDirectory("paper-adaptive-bound");
    const CommandResult r = runSoro("run " + std::string(SORO_SOURCE_DIR) +
                                    "/scenes/paper/aopc.xml --duration 6 --quiet --set \"Control/adapt.stiffnessBounds=0.97 1.5\" --output " +
                                    dir.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const CsvTable table = readCsv(dir / "aopc.csv");
    const size_t s = table.find("stiffness_fem"), flag = table.find("stiffness_fem.at_bound"), error = table.find("error_norm");
    ASSERT_LT(flag, table.columns.size());
    long flagged = 0;
    const long rows = static_cast<long>(table.rows.size());
    double smallest = 2;
    for (size_t k = 0; k < table.rows.size(); ++k) {
        const auto& cells = table.rows[k];
        smallest = std::min(smallest, std::stod(cells.at(s)));
        if (cells.at(flag) == "1") {
            ++flagged;
            EXPECT_EQ(std::stod(cells.at(s)), 0.97) << "row " << k;  // flagged: exactly at the bound
        }
    }
    const double lastError = std::stod(table.rows.back().at(error));
    EXPECT_GT(rows, 100);
    EXPECT_GE(smallest, 0.97);
    EXPECT_GT(flagged, 0);
    EXPECT_LT(lastError, 1.0);
}
