#pragma once
// Readers of `soro experiment paper`'s outputs and the acceptance of a closed/open-loop pair,
// shared by the experiment tests (test_paper_experiment.cpp, test_paper_experiment_long.cpp).
#include "../core/SceneTestUtil.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace soro::test {

// table1.csv: experiment -> column -> value.
inline std::map<std::string, std::map<std::string, double>> readTable(const std::filesystem::path& file, std::string* header = nullptr) {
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
inline std::pair<double, long> meanAfter(const std::filesystem::path& file, const std::string& column, double from) {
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
inline void expectPairAccepted(const std::filesystem::path& dir, bool nominal) {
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

}  // namespace soro::test
