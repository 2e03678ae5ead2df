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

// A CSV file: its header's columns and its rows' cells.
struct CsvTable {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
    // The index of a column (columns.size() when there is none).
    size_t find(const std::string& name) const { return static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin()); }
};
inline std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    return cells;
}
inline CsvTable readCsv(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::string line;
    CsvTable table;
    if (std::getline(in, line)) table.columns = splitCsvLine(line);
    while (std::getline(in, line)) table.rows.push_back(splitCsvLine(line));
    return table;
}

// Mean of a CSV column over the rows with control_time > from (s), and the row count.
inline std::pair<double, long> meanAfter(const std::filesystem::path& file, const std::string& column, double from) {
    const CsvTable table = readCsv(file);
    const size_t at = table.find(column), timeAt = table.find("control_time");
    double sum = 0;
    long n = 0;
    for (const auto& cells : table.rows)
        if (std::stod(cells.at(timeAt)) > from) {
            sum += std::stod(cells.at(at));
            ++n;
        }
    return {n ? sum / static_cast<double>(n) : NAN, static_cast<long>(table.rows.size())};
}

// Experiment `closed` at least 3x better than `open` in average error, and stable: its error over
// the last 2 s of its `seconds` of control no larger than over the run. Returns that last-2-s error.
inline double expectBetterAndStable(const std::filesystem::path& dir, const std::string& closed, const std::string& open,
                                    double seconds) {
    const auto table = readTable(dir / "table1.csv");
    EXPECT_TRUE(table.count(closed) && table.count(open)) << dir;
    if (!table.count(closed) || !table.count(open)) return NAN;
    const double c = table.at(closed).at("average_error_mm"), o = table.at(open).at("average_error_mm");
    const double lastTwoSeconds = meanAfter(dir / (closed + ".csv"), "error_norm", seconds - 2).first;
    std::printf("%s: %s %.3f mm (last 2 s %.3f), %s %.3f mm (x%.1f)\n", dir.filename().c_str(), closed.c_str(), c, lastTwoSeconds,
                open.c_str(), o, o / c);
    EXPECT_GE(o / c, 3.0) << dir << " " << closed;
    EXPECT_LE(lastTwoSeconds, c) << dir << " " << closed;
    return lastTwoSeconds;
}

// The positioning pair: expectBetterAndStable with the scenes' gains. `nominal`: also below the
// paper's CPC 2.46 mm and within 3 sigma of the sensor noise (0.3 mm) over the last 2 s.
inline void expectPairAccepted(const std::filesystem::path& dir, bool nominal) {
    const double lastTwoSeconds = expectBetterAndStable(dir, "cpc", "opc", 8.0);
    const auto table = readTable(dir / "table1.csv");
    ASSERT_TRUE(table.count("cpc") && table.count("opc")) << dir;
    EXPECT_EQ(table.at("cpc").at("mu"), 0.12);
    EXPECT_EQ(table.at("opc").at("mu"), 0.5);
    if (!nominal) return;
    EXPECT_LT(table.at("cpc").at("average_error_mm"), 2.46) << dir;
    EXPECT_LT(lastTwoSeconds, 0.3) << dir;
}

}  // namespace soro::test
