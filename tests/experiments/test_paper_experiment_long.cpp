// The longer runs of `soro experiment paper` (label "long", outside the default CI run; about
// 20 min on 2 cores): the disturbance and tracking pairs against the acceptance of the control
// issue, and the closed loop stable and 3x better in every pair under other plant stiffnesses
// (E -30% and +30% of the observer's; there the adaptive pair too) and with the D experiments' ball 2.5 and 5 times heavier.
#include "ExperimentTestUtil.h"

#include <tuple>

using namespace soro::test;

TEST(PaperExperiment, DisturbanceAndTrackingPairsMeetTheAcceptance) {
    // CPCD/OPCD (the ball) and CTC/OTC (the circle): closed loop at least 3x better than open loop
    // in average error, below the paper's averages (CPCD 3.23 mm, CTC 1.94 mm), and CPCD below
    // 0.3 mm over its last 2 s.
    const auto dir = freshDirectory("paper-others");
    const CommandResult r = runSoro("experiment paper --only cpcd,opcd,ctc,otc --jobs 2 --no-figures --output " + dir.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto table = readTable(dir / "table1.csv");
    for (const auto& [closed, open, paper] : {std::tuple<const char*, const char*, double>{"cpcd", "opcd", 3.23}, {"ctc", "otc", 1.94}}) {
        ASSERT_TRUE(table.count(closed) && table.count(open)) << r.output;
        const double c = table.at(closed).at("average_error_mm"), o = table.at(open).at("average_error_mm");
        std::printf("%s %.3f mm, %s %.3f mm (x%.1f)\n", closed, c, open, o, o / c);
        EXPECT_GE(o / c, 3.0) << closed;
        EXPECT_LT(c, paper) << closed;
    }
    // Positioning with the ball: within 3 sigma of the sensor noise over the last 2 s as well.
    const double lastTwoSeconds = meanAfter(dir / "cpcd.csv", "error_norm", 6.0).first;
    std::printf("cpcd last 2 s %.3f mm\n", lastTwoSeconds);
    EXPECT_LT(lastTwoSeconds, 0.3);
    EXPECT_EQ(table.at("cpcd").at("mu"), 0.06);
    EXPECT_EQ(table.at("ctc").at("mu"), 0.12);
    // One period of tracking at T = 30 ms.
    EXPECT_EQ(meanAfter(dir / "ctc.csv", "error_norm", -1).second, 1048);
}

TEST(PaperExperiment, ClosedLoopStaysBetterForPlantStiffnessErrors) {
    // Plant E = 126 and 234 kPa, -30% and +30% of the observer's 180 kPa: all three pairs, the
    // closed loop at least 3x better than the open loop and stable. The goals are relative to the
    // start (origin="start"), so each plant gets the same move from where it rests.
    for (const double E : {126.0, 234.0}) {
        const auto dir = freshDirectory("paper-E" + std::to_string(static_cast<int>(E)));
        const CommandResult r =
            runSoro("experiment paper --jobs 2 --no-figures --output " + dir.string() + " --set Plant/fem.youngModulus=" + std::to_string(E));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        expectPairAccepted(dir, false);
        expectBetterAndStable(dir, "cpcd", "opcd", 8.0);
        expectBetterAndStable(dir, "ctc", "otc", 10 * M_PI);
        // The adaptive pair, without retuning (docs/control.md, "Other plants"): the open loop at
        // least 5x below the fixed observer's nominal 12.2 mm, the closed loop within 3 sigma of the
        // noise over its last 2 s.
        const auto table = readTable(dir / "table1.csv");
        ASSERT_TRUE(table.count("aopc") && table.count("acpc")) << r.output;
        EXPECT_LT(table.at("aopc").at("average_error_mm"), 12.2 / 5) << E;
        EXPECT_LT(meanAfter(dir / "acpc.csv", "error_norm", 6.0).first, 0.3) << E;
    }
}

TEST(PaperExperiment, DisturbancePairStaysBetterForHeavierBalls) {
    // The ball 2.5 and 5 times heavier than the scenes' 20 g (the observer still knows nothing of
    // it): CPCD at least 3x better than OPCD and stable.
    for (const char* mass : {"0.05", "0.1"}) {
        const auto dir = freshDirectory(std::string("paper-ball-") + mass);
        const CommandResult r = runSoro("experiment paper --only cpcd,opcd --jobs 2 --no-figures --output " + dir.string() +
                                        " --set Disturbance/ball.mass=" + mass);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        expectBetterAndStable(dir, "cpcd", "opcd", 8.0);
    }
}
