#pragma once
// Reads the CSV files that WriteState writes, for tests.
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace soro::test {

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;

    size_t column(const std::string& name) const {
        for (size_t i = 0; i < header.size(); ++i)
            if (header[i] == name) return i;
        throw std::runtime_error("no column " + name);
    }
    std::vector<double> values(const std::string& name) const {
        size_t c = column(name);
        std::vector<double> out;
        for (const auto& r : rows) out.push_back(r.at(c));
        return out;
    }
};

inline CsvTable readCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    CsvTable table;
    std::string line;
    std::getline(in, line);
    std::stringstream hs(line);
    for (std::string cell; std::getline(hs, cell, ',');) table.header.push_back(cell);
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream rs(line);
        for (std::string cell; std::getline(rs, cell, ',');) row.push_back(std::stod(cell));
        if (row.size() != table.header.size()) throw std::runtime_error("ragged row in " + path);
        table.rows.push_back(row);
    }
    return table;
}

}  // namespace soro::test
