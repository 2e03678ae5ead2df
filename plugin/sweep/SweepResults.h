#pragma once
// Durable results of a sweep, in DIR/results.csv and DIR/results.jsonl (docs/sweeps.md). Each
// finished variant is appended at once, flushed and fsync'ed: first its JSON line, then its CSV
// row, so the CSV row is the record that the variant is done. CSV columns: variant, the
// parameters, the metrics, status (ok | failed), message, seconds; RFC 4180 quoting; numbers with
// shortest round-trip digits, NaN as an empty field ("nan" in JSON is null).
// Resume: open() reads the rows already there; a row cut short by a kill (no final newline) is
// removed, and JSON lines of variants without a CSV row are dropped, so every variant is in both
// files exactly once.
#include <cstdio>
#include <set>
#include <string>
#include <vector>

namespace soro::sweep {

struct VariantResult {
    int variant = 0;
    std::vector<std::string> parameters;  // values as written
    std::vector<double> metrics;
    std::string status = "ok";            // ok | failed
    std::string message;
    double seconds = 0;
};

class SweepResults {
public:
    // Opens (creates) DIR's results for these columns. With resume, the rows already recorded are
    // kept (the header must match: throws std::runtime_error naming the difference); without,
    // existing results are an error (so that nothing is overwritten by mistake).
    SweepResults(const std::string& directory, std::vector<std::string> parameterNames, std::vector<std::string> metricNames, bool resume);
    ~SweepResults();
    SweepResults(const SweepResults&) = delete;
    SweepResults& operator=(const SweepResults&) = delete;

    // Variants recorded (read at open, plus those appended since).
    const std::set<int>& getRecorded() const { return recorded_; }
    // The parameter values recorded for a variant (to check that a resumed sweep is the same sweep).
    const std::vector<std::string>* findRecordedParameters(int variant) const;
    // Appends one variant to both files, flushed and synced. Not thread-safe: one writer.
    void append(const VariantResult& result);
    // Every row of results.csv, in file order (for summaries and tests).
    static std::vector<VariantResult> readCsv(const std::string& path, size_t parameterCount, size_t metricCount);

    std::string getCsvPath() const { return csvPath_; }
    std::string getJsonPath() const { return jsonPath_; }
    std::vector<std::string> getHeader() const;

private:
    std::string csvPath_, jsonPath_;
    std::vector<std::string> parameterNames_, metricNames_;
    std::FILE* csv_ = nullptr;
    std::FILE* json_ = nullptr;
    bool headerPending_ = false;
    std::set<int> recorded_;
    std::vector<std::pair<int, std::vector<std::string>>> recordedParameters_;
};

// One CSV line (no newline) of fields, quoted where needed; and its inverse over a whole file's
// text (quoted fields may hold commas, quotes and newlines).
std::string formatCsvRow(const std::vector<std::string>& fields);
std::vector<std::vector<std::string>> parseCsv(const std::string& text);

}  // namespace soro::sweep
