// The soro command end to end: exit codes, diagnostics on stderr, outputs, --set, components.
#include "SceneTestUtil.h"

using namespace soro::test;

TEST(Cli, RunWritesOutputsAndASummary) {
    auto dir = freshDirectory("cli-run");
    auto r = runSoro("run " + scenePath("pendulum.xml") + " --duration 0.5 --output " + dir.string());
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("pendulum: 50 samples"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("ms per sample"), std::string::npos) << r.output;
    std::string csv = readFile(dir / "pendulum.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 52);  // header + samples 0..50
}

TEST(Cli, SamplesAndSetOverride) {
    auto dir = freshDirectory("cli-set");
    auto r = runSoro("run " + scenePath("pendulum.xml") + " --samples 3 --quiet --set 'Pendulum/hinge.angle=0' --output " +
                  dir.string());
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(r.output.empty()) << r.output;
    std::string csv = readFile(dir / "pendulum.csv");
    // At zero angle the bob hangs still at x = 0.
    EXPECT_NE(csv.find("\n0.029999999999999999,0,0,-500,"), std::string::npos) << csv;
}

TEST(Cli, CheckValidAndInvalidScenes) {
    auto ok = runSoro("check " + scenePath("double_pendulum.xml"));
    EXPECT_EQ(ok.exitCode, 0) << ok.output;
    EXPECT_NE(ok.output.find("ok ("), std::string::npos);

    auto dir = freshDirectory("cli-check");
    writeFile(dir / "bad.xml", sceneXml("    <RigidBody name=\"bob\" mass=\"1\" axsi=\"1\"/>\n    <PinJiont/>\n"));
    auto bad = runSoro("check " + (dir / "bad.xml").string());
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.output.find((dir / "bad.xml").string() + ":2:36: error: RigidBody 'bob': unknown attribute 'axsi'"),
              std::string::npos)
        << bad.output;
    EXPECT_NE(bad.output.find(":3:5: error: unknown component 'PinJiont' (did you mean 'PinJoint'?)"), std::string::npos)
        << bad.output;
}

TEST(Cli, UsageErrorsExitWithTwo) {
    EXPECT_EQ(runSoro("").exitCode, 2);
    EXPECT_EQ(runSoro("run").exitCode, 2);
    EXPECT_EQ(runSoro("run " + scenePath("pendulum.xml") + " --duration 1 --samples 3").exitCode, 2);
    EXPECT_EQ(runSoro("frobnicate").exitCode, 2);
    auto bad = runSoro("run " + scenePath("pendulum.xml") + " --set nonsense");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.output.find("expected PATH=VALUE"), std::string::npos) << bad.output;
}

TEST(Cli, RuntimeFailureExitsWithOne) {
    // An output path that cannot be created is a runtime failure, not a scene error.
    auto dir = freshDirectory("cli-runtime");
    writeFile(dir / "file", "not a directory");
    auto r = runSoro("run " + scenePath("pendulum.xml") + " --samples 2 --output " + (dir / "file" / "sub").string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("soro: error:"), std::string::npos) << r.output;
}

TEST(Cli, VersionHelpAndComponents) {
    auto version = runSoro("--version");
    EXPECT_EQ(version.exitCode, 0);
    EXPECT_EQ(version.output, "soro " SORO_VERSION_STRING "\n");
    EXPECT_EQ(runSoro("--help").exitCode, 0);
    auto pin = runSoro("components PinJoint");
    EXPECT_EQ(pin.exitCode, 0);
    EXPECT_NE(pin.output.find("angle : real = 0 [deg]"), std::string::npos) << pin.output;
    auto typo = runSoro("components PinJiont");
    EXPECT_EQ(typo.exitCode, 2);
    EXPECT_NE(typo.output.find("did you mean 'PinJoint'?"), std::string::npos) << typo.output;
}
