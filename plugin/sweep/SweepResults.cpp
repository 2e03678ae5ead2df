#include "sweep/SweepResults.h"

#include "sweep/Expression.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace soro::sweep {

namespace fs = std::filesystem;

namespace {

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Rewrites a file atomically (temporary file, fsync, rename).
void replaceFile(const std::string& path, const std::string& text) {
    const std::string temporary = path + ".tmp";
    {
        std::FILE* f = std::fopen(temporary.c_str(), "wb");
        if (!f) throw std::runtime_error("cannot write " + temporary);
        std::fwrite(text.data(), 1, text.size(), f);
        std::fflush(f);
        ::fsync(fileno(f));
        std::fclose(f);
    }
    fs::rename(temporary, path);
}

// NaN as an empty field.
std::string formatNumber(double value) {
    if (!std::isfinite(value)) return std::isnan(value) ? "" : (value > 0 ? "inf" : "-inf");
    return formatShortest(value);
}

double parseNumber(const std::string& text) {
    if (text.empty()) return std::nan("");
    if (text == "inf") return INFINITY;
    if (text == "-inf") return -INFINITY;
    double v = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    return ec == std::errc() ? v : std::nan("");
}

void writeSynced(std::FILE* f, const std::string& text, const std::string& path) {
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0 || ::fsync(fileno(f)) != 0)
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

}  // namespace

std::string formatCsvRow(const std::vector<std::string>& fields) {
    std::string line;
    for (size_t i = 0; i < fields.size(); ++i) {
        if (i) line += ',';
        const std::string& f = fields[i];
        if (f.find_first_of(",\"\n\r") == std::string::npos) {
            line += f;
            continue;
        }
        line += '"';
        for (char c : f) line += c == '"' ? std::string("\"\"") : std::string(1, c);
        line += '"';
    }
    return line;
}

std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> row;
    std::string field;
    bool quoted = false, any = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
                field += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                field += c;
            }
        } else if (c == '"') {
            quoted = true;
            any = true;
        } else if (c == ',') {
            row.push_back(field);
            field.clear();
            any = true;
        } else if (c == '\n') {
            row.push_back(field);
            rows.push_back(row);
            row.clear();
            field.clear();
            any = false;
        } else if (c != '\r') {
            field += c;
            any = true;
        }
    }
    if (any) {
        row.push_back(field);
        rows.push_back(row);
    }
    return rows;
}

SweepResults::SweepResults(const std::string& directory, std::vector<std::string> parameterNames, std::vector<std::string> metricNames, bool resume)
    : csvPath_((fs::path(directory) / "results.csv").string()),
      jsonPath_((fs::path(directory) / "results.jsonl").string()),
      parameterNames_(std::move(parameterNames)),
      metricNames_(std::move(metricNames)) {
    fs::create_directories(directory);
    std::error_code ec;
    const bool exists = fs::exists(csvPath_, ec) && fs::file_size(csvPath_, ec) > 0;
    if (exists && !resume)
        throw std::runtime_error(csvPath_ + " exists: pass --resume to continue that sweep, or choose another --output");
    const std::vector<std::string> header = getHeader();
    if (exists) {
        // Keep the complete rows only (a kill may have cut the last one).
        std::string text = readText(csvPath_);
        const size_t end = text.rfind('\n');
        if (end == std::string::npos) text.clear();
        else if (end + 1 != text.size()) text.resize(end + 1);
        std::vector<std::vector<std::string>> rows = parseCsv(text);
        if (rows.empty() || rows.front() != header)
            throw std::runtime_error(csvPath_ + ": its columns are not this sweep's (" + (rows.empty() ? std::string("no header") : formatCsvRow(rows.front())) +
                                     " vs " + formatCsvRow(header) + "): resume only the same sweep, or choose another --output");
        for (size_t r = 1; r < rows.size(); ++r) {
            if (rows[r].size() != header.size()) throw std::runtime_error(csvPath_ + ": row " + std::to_string(r + 1) + " has " + std::to_string(rows[r].size()) + " fields, expected " + std::to_string(header.size()));
            const int variant = std::stoi(rows[r][0]);
            recorded_.insert(variant);
            recordedParameters_.emplace_back(variant, std::vector<std::string>(rows[r].begin() + 1, rows[r].begin() + 1 + static_cast<long>(parameterNames_.size())));
        }
        replaceFile(csvPath_, text);
        // The JSON lines of the recorded variants, once each.
        std::string kept;
        std::set<int> seen;
        std::stringstream in(fs::exists(jsonPath_, ec) ? readText(jsonPath_) : std::string());
        std::string line;
        while (std::getline(in, line)) {
            if (in.eof()) break;  // no final newline: cut short
            nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
            if (j.is_discarded() || !j.contains("variant")) continue;
            const int variant = j["variant"].get<int>();
            if (recorded_.count(variant) && seen.insert(variant).second) kept += line + "\n";
        }
        replaceFile(jsonPath_, kept);
    }
    csv_ = std::fopen(csvPath_.c_str(), "ab");
    json_ = std::fopen(jsonPath_.c_str(), "ab");
    if (!csv_ || !json_) throw std::runtime_error("cannot write the results in " + directory);
    headerPending_ = !exists;  // written with the first row: a sweep that stops before any leaves no file to resume
}

SweepResults::~SweepResults() {
    if (csv_) std::fclose(csv_);
    if (json_) std::fclose(json_);
}

std::vector<std::string> SweepResults::getHeader() const {
    std::vector<std::string> h{"variant"};
    h.insert(h.end(), parameterNames_.begin(), parameterNames_.end());
    h.insert(h.end(), metricNames_.begin(), metricNames_.end());
    h.insert(h.end(), {"status", "message", "seconds"});
    return h;
}

const std::vector<std::string>* SweepResults::findRecordedParameters(int variant) const {
    for (const auto& [v, p] : recordedParameters_)
        if (v == variant) return &p;
    return nullptr;
}

void SweepResults::append(const VariantResult& r) {
    // JSON line first, then the CSV row (the record that the variant is done).
    nlohmann::json j;
    j["variant"] = r.variant;
    nlohmann::json parameters = nlohmann::json::object(), metrics = nlohmann::json::object();
    for (size_t i = 0; i < parameterNames_.size(); ++i) parameters[parameterNames_[i]] = i < r.parameters.size() ? r.parameters[i] : "";
    for (size_t i = 0; i < metricNames_.size(); ++i) {
        const double v = i < r.metrics.size() ? r.metrics[i] : std::nan("");
        metrics[metricNames_[i]] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    }
    j["parameters"] = parameters;
    j["metrics"] = metrics;
    j["status"] = r.status;
    j["message"] = r.message;
    j["seconds"] = r.seconds;
    writeSynced(json_, j.dump() + "\n", jsonPath_);
    if (headerPending_) {
        writeSynced(csv_, formatCsvRow(getHeader()) + "\n", csvPath_);
        headerPending_ = false;
    }

    std::vector<std::string> fields{std::to_string(r.variant)};
    for (size_t i = 0; i < parameterNames_.size(); ++i) fields.push_back(i < r.parameters.size() ? r.parameters[i] : "");
    for (size_t i = 0; i < metricNames_.size(); ++i) fields.push_back(formatNumber(i < r.metrics.size() ? r.metrics[i] : std::nan("")));
    fields.insert(fields.end(), {r.status, r.message, formatNumber(r.seconds)});
    writeSynced(csv_, formatCsvRow(fields) + "\n", csvPath_);
    recorded_.insert(r.variant);
    recordedParameters_.emplace_back(r.variant, r.parameters);
}

std::vector<VariantResult> SweepResults::readCsv(const std::string& path, size_t parameterCount, size_t metricCount) {
    std::vector<VariantResult> out;
    std::vector<std::vector<std::string>> rows = parseCsv(readText(path));
    for (size_t r = 1; r < rows.size(); ++r) {
        const auto& f = rows[r];
        if (f.size() != 1 + parameterCount + metricCount + 3) continue;
        VariantResult v;
        v.variant = std::stoi(f[0]);
        v.parameters.assign(f.begin() + 1, f.begin() + 1 + static_cast<long>(parameterCount));
        for (size_t i = 0; i < metricCount; ++i) v.metrics.push_back(parseNumber(f[1 + parameterCount + i]));
        v.status = f[1 + parameterCount + metricCount];
        v.message = f[2 + parameterCount + metricCount];
        v.seconds = parseNumber(f[3 + parameterCount + metricCount]);
        out.push_back(std::move(v));
    }
    return out;
}

}  // namespace soro::sweep
