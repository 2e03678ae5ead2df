// `soro experiment paper` on the Diamond robot (scenes/paper/, docs/control.md): the positioning
// pair against the acceptance of the control issue (closed loop at least 3x better than open loop
// in average error, below the paper's CPC 2.46 mm, below 3 sigma = 0.3 mm over the last 2 s), the
// closed loop stable and 3x better under other plant stiffnesses (E -30% and +30% of the
// observer's), the outputs (table1.csv columns, one CSV row per control sample, figures), and
// determinism for a seed; the disturbance and tracking pairs against the same acceptance.
#include "../core/SceneTestUtil.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

using namespace soro::test;

namespace {

// table1.csv: experiment -> column -> value.
std::map<std::string, std::map<std::string, double>> readTable(const std::filesystem::path& file, std::string* header = nullptr) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    if (header) *header = line;
    std::vector<std::string> columns;
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) columns.push_back(c);
    std::map<std::string, std::map<std::string, double>> table;
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::string name, cell;
        std::getline(row, name, ',');
        for (size_t i = 1; i < columns.size() && std::getline(row, cell, ','); ++i) table[name][columns[i]] = std::stod(cell);
    }
    return table;
}

// Mean of a CSV column over the rows with control_time > from (s), and the row count.
std::pair<double, long> meanAfter(const std::filesystem::path& file, const std::string& column, double from) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> columns;
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) columns.push_back(c);
    const size_t at = std::find(columns.begin(), columns.end(), column) - columns.begin();
    const size_t timeAt = std::find(columns.begin(), columns.end(), "control_time") - columns.begin();
    double sum = 0;
    long n = 0, rows = 0;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
        ++rows;
        if (std::stod(cells.at(timeAt)) > from) {
            sum += std::stod(cells.at(at));
            ++n;
        }
    }
    return {n ? sum / static_cast<double>(n) : NAN, rows};
}

// Closed loop at least 3x better than open loop in average error, and stable: its error over the
// last 2 s no larger than over the run. `nominal`: also below the paper's CPC 2.46 mm and within
// 3 sigma of the sensor noise (0.3 mm) over the last 2 s.
void expectPairAccepted(const std::filesystem::path& dir, bool nominal) {
    const auto table = readTable(dir / "table1.csv");
    ASSERT_TRUE(table.count("cpc") && table.count("opc")) << dir;
    const double closed = table.at("cpc").at("average_error_mm"), open = table.at("opc").at("average_error_mm");
    const double lastTwoSeconds = meanAfter(dir / "cpc.csv", "error_norm", 6.0).first;
    std::printf("%s: CPC %.3f mm (last 2 s %.3f), OPC %.3f mm (x%.1f)\n", dir.filename().c_str(), closed, lastTwoSeconds, open,
                open / closed);
    EXPECT_GE(open / closed, 3.0) << dir;
    EXPECT_LE(lastTwoSeconds, closed) << dir;
    EXPECT_EQ(table.at("cpc").at("mu"), 0.12);
    EXPECT_EQ(table.at("opc").at("mu"), 0.5);
    if (!nominal) return;
    EXPECT_LT(closed, 2.46) << dir;
    EXPECT_LT(lastTwoSeconds, 0.3) << dir;
}

}  // namespace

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
    if (std::filesystem::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0)
        EXPECT_TRUE(std::filesystem::exists(dir / "fig3_positioning.png")) << r.output;
}

TEST(PaperExperiment, DisturbanceAndTrackingPairsMeetTheAcceptance) {
    // CPCD/OPCD (the ball) and CTC/OTC (the circle): closed loop at least 3x better than open loop
    // in average error, and below the paper's averages (CPCD 3.23 mm, CTC 1.94 mm).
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
    EXPECT_EQ(table.at("cpcd").at("mu"), 0.06);
    EXPECT_EQ(table.at("ctc").at("mu"), 0.12);
    // One period of tracking at T = 30 ms.
    EXPECT_EQ(meanAfter(dir / "ctc.csv", "error_norm", -1).second, 1048);
}

TEST(PaperExperiment, ClosedLoopStaysBetterForPlantStiffnessErrors) {
    // Plant E = 126 and 234 kPa: -30% and +30% of the observer's 180 kPa.
    for (const double E : {126.0, 234.0}) {
        const auto dir = freshDirectory("paper-E" + std::to_string(static_cast<int>(E)));
        const CommandResult r = runSoro("experiment paper --only cpc,opc --jobs 2 --no-figures --output " + dir.string() +
                                        " --set Plant/fem.youngModulus=" + std::to_string(E));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        expectPairAccepted(dir, false);
    }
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
