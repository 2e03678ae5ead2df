// Sweep files (sweep/SweepFile.h): the generators' variants, and the diagnostics of bad files with
// their file, line and column.
#include "../core/SceneTestUtil.h"
#include "SweepBeam.h"
#include "sweep/SweepFile.h"
#include "sweep/SweepRunner.h"

#include <gtest/gtest.h>

#include <set>

using namespace soro;
using namespace soro::sweep;
using namespace soro::test;

namespace {

// Writes a sweep file beside the beam scene and returns its path.
std::string writeSweep(const std::string& name, const std::string& xml) {
    const auto dir = freshDirectory("sweep-file-" + name);
    writeSweepBeamScene(dir);
    writeFile(dir / "sweep.xml", xml);
    return (dir / "sweep.xml").string();
}

// Reads the sweep (and makes its variants) expecting the first diagnostic at `token`.
void expectSweepErrorAt(const std::string& xml, const std::string& token, const std::string& fragment, bool validate = false) {
    const std::string path = writeSweep("error", xml);
    const auto [line, column] = lineColumn(xml, token);
    try {
        SweepPlan plan(path);
        if (validate) {
            std::vector<int> all;
            for (const Variant& v : plan.getVariants()) all.push_back(v.index);
            plan.validate(all);
        }
        ADD_FAILURE() << "expected an error containing: " << fragment;
    } catch (const SceneError& e) {
        ASSERT_FALSE(e.diagnostics().empty());
        const Diagnostic& d = e.diagnostics().front();
        EXPECT_EQ(d.location.file, path) << d.str();
        EXPECT_EQ(d.location.line, line) << d.str();
        EXPECT_EQ(d.location.column, column) << d.str();
        EXPECT_NE(d.message.find(fragment), std::string::npos) << "message: " << d.message << "\nexpected: " << fragment;
    }
}

const std::string kSet = R"(    <Set path="Beam/North/points.position" value="{via} 5 9  99 5 9"/>
)";

}  // namespace

TEST(SweepFile, GridIsEveryCombinationLastParameterFastest) {
    const std::string path = writeSweep("grid", sweepXml("generator=\"grid\"", R"(    <Parameter name="via" min="30" max="70" count="3"/>
    <Parameter name="pull" path="Beam/Bottom/bottom.pullPoint" values="-10 5 1; -10 5 0"/>
)" + kSet));
    SweepPlan plan(path);
    const auto& v = plan.getVariants();
    ASSERT_EQ(v.size(), 6u);
    const std::vector<std::vector<std::string>> expected{{"30", "-10 5 1"}, {"30", "-10 5 0"}, {"50", "-10 5 1"},
                                                         {"50", "-10 5 0"}, {"70", "-10 5 1"}, {"70", "-10 5 0"}};
    for (size_t i = 0; i < v.size(); ++i) {
        EXPECT_EQ(v[i].index, static_cast<int>(i));
        EXPECT_EQ(v[i].values, expected[i]);
        ASSERT_EQ(v[i].overrides.size(), 2u);
        EXPECT_EQ(v[i].overrides[0].path, "Beam/Bottom/bottom.pullPoint");
        EXPECT_EQ(v[i].overrides[0].value, expected[i][1]);
        EXPECT_EQ(v[i].overrides[1].value, expected[i][0] + " 5 9  99 5 9");
    }
    EXPECT_EQ(plan.describe(v[3]), "via=50, pull=-10 5 0");
}

TEST(SweepFile, ListRandomAndLatin) {
    SweepPlan list(writeSweep("list", sweepXml("generator=\"list\"", R"(    <Parameter name="via" min="30" max="70"/>
    <Variant via="35"/>
    <Variant via="65"/>
)" + kSet)));
    ASSERT_EQ(list.getVariants().size(), 2u);
    EXPECT_EQ(list.getVariants()[1].overrides[0].value, "65 5 9  99 5 9");

    // random: inside the range, the same for the same seed, another for another seed.
    auto randomValues = [&](const std::string& generator, int seed) {
        SweepPlan plan(writeSweep(generator, sweepXml("generator=\"" + generator + "\" count=\"20\" seed=\"" + std::to_string(seed) + "\"",
                                                      "    <Parameter name=\"via\" min=\"30\" max=\"70\"/>\n"
                                                      "    <Parameter name=\"z\" min=\"0\" max=\"1\"/>\n" + kSet)));
        std::vector<std::pair<double, double>> values;
        for (const Variant& v : plan.getVariants()) values.emplace_back(std::stod(v.values[0]), std::stod(v.values[1]));
        return values;
    };
    const auto a = randomValues("random", 7), b = randomValues("random", 7), c = randomValues("random", 8);
    ASSERT_EQ(a.size(), 20u);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    for (const auto& [via, z] : a) {
        EXPECT_GE(via, 30);
        EXPECT_LE(via, 70);
        EXPECT_GE(z, 0);
        EXPECT_LE(z, 1);
    }
    // latin: each parameter's range cut in 20 strata, each stratum holds exactly one variant.
    const auto l = randomValues("latin", 7);
    std::set<int> viaStrata, zStrata;
    for (const auto& [via, z] : l) {
        viaStrata.insert(static_cast<int>((via - 30) / 40 * 20));
        zStrata.insert(static_cast<int>(z * 20));
    }
    EXPECT_EQ(viaStrata.size(), 20u);
    EXPECT_EQ(zStrata.size(), 20u);
}

TEST(SweepFile, BadFilesNameTheFileLineAndColumn) {
    const std::string param = "    <Parameter name=\"via\" values=\"30 50\"/>\n";
    expectSweepErrorAt(sweepXml("generater=\"grid\"", param + kSet), "generater=", "unknown attribute 'generater' (did you mean 'generator'?)");
    expectSweepErrorAt(sweepXml("generator=\"grd\"", param + kSet), "generator=", "expected grid, list, random or latin, got 'grd' (did you mean 'grid'?)");
    expectSweepErrorAt(sweepXml("generator=\"random\"", param + kSet), "<Sweep", "generator 'random' needs 'count'");
    expectSweepErrorAt(sweepXml("count=\"5\"", param + kSet), "count=", "'count' is for the random and latin generators");
    expectSweepErrorAt(sweepXml("", param + kSet + "    <Workspce samples=\"10\"/>\n"), "<Workspce", "unknown element <Workspce> (did you mean 'Workspace'?)");
    expectSweepErrorAt(sweepXml("", "    <Parameter name=\"via\" values=\"30 fifty\"/>\n" + kSet), "values=", "level 'fifty' is not a number");
    expectSweepErrorAt(sweepXml("", "    <Parameter name=\"via\" min=\"70\" max=\"30\" count=\"2\"/>\n" + kSet), "max=", "max 30 is below min 70");
    expectSweepErrorAt(sweepXml("", "    <Parameter name=\"via\" min=\"30\" max=\"70\"/>\n" + kSet), "<Parameter", "a grid needs 'count'");
    expectSweepErrorAt(sweepXml("", "    <Parameter name=\"via\" values=\"30\" min=\"1\"/>\n" + kSet), "values=", "give either 'values' or 'min'");
    expectSweepErrorAt(sweepXml("", param + "    <Parameter name=\"via\" values=\"1\"/>\n" + kSet), "<Parameter name=\"via\" values=\"1\"", "a second parameter named 'via'");
    expectSweepErrorAt(sweepXml("generator=\"latin\" count=\"4\"", param + kSet), "<Parameter", "the latin generator needs 'min' and 'max'");
    expectSweepErrorAt(sweepXml("", param + kSet + "    <Accuracy controller=\"Beam/controller\"/>\n"), "<Sweep", "<Accuracy> needs <Workspace>");
    expectSweepErrorAt(sweepXml("", param + kSet + "    <Workspace samples=\"2\"/>\n"), "samples=", "must be at least 4");
    expectSweepErrorAt(sweepXml("generator=\"list\"", "    <Parameter name=\"via\" min=\"1\" max=\"2\"/>\n    <Variant vai=\"1\"/>\n" + kSet), "vai=",
                       "unknown attribute 'vai' (did you mean 'via'?)");
    // Variant counts beyond kMaxVariants are refused before anything is generated (found by
    // fuzz_sweep: count="0111111111111118" ran out of time and memory).
    expectSweepErrorAt(sweepXml("generator=\"latin\" count=\"0111111111111118\"", "    <Parameter name=\"via\" min=\"1\" max=\"2\"/>\n" + kSet),
                       "count=", "must be at most 100000, got 0111111111111118");
    expectSweepErrorAt(sweepXml("", "    <Parameter name=\"via\" min=\"1\" max=\"2\" count=\"100001\"/>\n" + kSet), "count=", "must be at most 100000");
    expectSweepErrorAt(sweepXml("", "    <Parameter name=\"via\" min=\"1\" max=\"2\" count=\"1000\"/>\n    <Parameter name=\"b\" min=\"1\" max=\"2\" count=\"101\"/>\n" + kSet),
                       "<Sweep", "the grid has 101000 variants (the product of the parameters' levels), more than 100000");
    expectSweepErrorAt("<?xml version=\"1.0\"?>\n<Sweep scene=\"missing.xml\">\n" + param + "</Sweep>\n", "scene=", "no file");
    expectSweepErrorAt("<?xml version=\"1.0\"?>\n<Node name=\"root\"/>\n", "<Node", "the root element of a sweep file must be <Sweep>");
    // An expression error points into the value, at the unknown name, and names the variant.
    const std::string typo = "    <Set path=\"Beam/North/points.position\" value=\"{vai} 5 9  99 5 9\"/>\n";
    expectSweepErrorAt(sweepXml("", param + typo), "vai}", "unknown name 'vai' (parameters: via; constant: pi) (variant 0: via=30)");
}

TEST(SweepFile, ValuesThatMakeAnInvalidSceneFailBeforeAnyRun) {
    // Variant 1 puts the via point 400 mm beyond the beam: the scene's diagnostic (at its
    // BarycentricMapping, as for a scene) names the variant, and a note points at the Set of the
    // sweep file that gave the value; variant 0 is fine.
    const std::string xml = sweepXml("", "    <Parameter name=\"via\" values=\"50 500\"/>\n" + kSet);
    const std::string path = writeSweep("invalid-scene", xml);
    try {
        SweepPlan plan(path);
        plan.validate({0, 1});
        ADD_FAILURE() << "variant 1 is invalid";
    } catch (const SceneError& e) {
        ASSERT_EQ(e.diagnostics().size(), 2u) << e.what();
        const Diagnostic& error = e.diagnostics()[0];
        EXPECT_EQ(error.location.file, (std::filesystem::path(path).parent_path() / "beam.xml").string());
        EXPECT_EQ(error.location.line, 17);  // the North node's BarycentricMapping
        EXPECT_NE(error.message.find("variant 1 (via=500): BarycentricMapping"), std::string::npos) << error.message;
        EXPECT_NE(error.message.find("point 0 (500 5 9) is 400 mm from the mesh"), std::string::npos) << error.message;
        const Diagnostic& note = e.diagnostics()[1];
        const auto [line, column] = lineColumn(xml, "value=\"{via}");
        EXPECT_EQ(note.severity, Diagnostic::Severity::Note);
        EXPECT_EQ(note.location.file, path);
        EXPECT_EQ(note.location.line, line);
        EXPECT_EQ(note.location.column, column);
        EXPECT_NE(note.message.find("variant 1 sets Beam/North/points.position=\"500 5 9  99 5 9\" here"), std::string::npos) << note.message;
    }
    // Through the command: exit code 2, no results written.
    const auto out = std::filesystem::path(path).parent_path() / "out";
    const CommandResult r = runSoro("sweep " + path + " --output " + out.string() + " --no-figures --quiet");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("variant 1 (via=500)"), std::string::npos) << r.output;
    EXPECT_TRUE(!std::filesystem::exists(out / "results.csv") || std::filesystem::file_size(out / "results.csv") == 0);
}

TEST(SweepFile, EveryShippedSweepReadsAndItsVariantsBuild) {
    int sweeps = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(SORO_SOURCE_DIR) + "/scenes")) {
        if (!entry.is_regular_file() || entry.path().extension() != ".xml" || readFile(entry.path()).find("<Sweep ") == std::string::npos) continue;
        SCOPED_TRACE(entry.path().string());
        // A sweep of a scene on reference data outside the repository (../shared/data) that is absent: skipped.
        const std::string text = readFile(entry.path());
        const size_t scene = text.find(" scene=\"") + 8;
        if (auto missing = missingSharedData(entry.path().parent_path() / text.substr(scene, text.find('"', scene) - scene))) {
            std::printf("skipped %s: %s is absent (reference data)\n", entry.path().c_str(), missing->c_str());
            continue;
        }
        ++sweeps;
        SweepPlan plan(entry.path().string());
        std::vector<int> all;
        for (const Variant& v : plan.getVariants()) all.push_back(v.index);
        EXPECT_GE(all.size(), 16u);
        EXPECT_NO_THROW(plan.validate(all));
    }
    EXPECT_GE(sweeps, 1);
}

TEST(SweepFile, AnErrorEveryVariantRepeatsIsReportedOnceAtThePath) {
    // A Set whose path names no element: the error points at path=, once, with a note for the
    // other variants.
    const std::string xml = sweepXml("", R"(    <Parameter name="via" values="40 50 60"/>
    <Set path="Beam/Nort/points.position" value="{via} 5 9  99 5 9"/>
)");
    const std::string path = writeSweep("repeated", xml);
    try {
        SweepPlan plan(path);
        plan.validate({0, 1, 2});
        ADD_FAILURE() << "the path names no element";
    } catch (const SceneError& e) {
        ASSERT_EQ(e.diagnostics().size(), 2u) << e.what();
        const Diagnostic& error = e.diagnostics()[0];
        const auto [line, column] = lineColumn(xml, "path=\"Beam/Nort");
        EXPECT_EQ(error.location.file, path);
        EXPECT_EQ(error.location.line, line);
        EXPECT_EQ(error.location.column, column);
        EXPECT_NE(error.message.find("variant 0 (via=40): no element named 'Nort' in 'Beam' (did you mean 'North'?)"), std::string::npos)
            << error.message;
        EXPECT_EQ(e.diagnostics()[1].severity, Diagnostic::Severity::Note);
        EXPECT_NE(e.diagnostics()[1].message.find("the same error in 2 more variants (1, 2)"), std::string::npos) << e.diagnostics()[1].message;
    }
}
