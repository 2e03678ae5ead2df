#include "control/WaypointTrajectory.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace soro {

namespace {

std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// The comma-separated fields of a line, trimmed.
std::vector<std::string> splitFields(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    std::string field;
    while (std::getline(in, field, ',')) fields.push_back(trim(field));
    if (!line.empty() && line.back() == ',') fields.push_back("");
    return fields;
}

// A whole field as a number; false when it is not one.
bool parseNumber(const std::string& text, double& out) {
    if (text.empty()) return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size() && errno == 0;
}

}  // namespace

std::string WaypointTrajectory::getResolvedPath() const { return file.getLocation().resolvePath(file.get()); }

void WaypointTrajectory::init(Scene&) {
    const std::string path = getResolvedPath();
    std::ifstream in(path);
    if (!in) fail(file, "cannot open '" + path + "'");
    auto failAt = [&](int line, const std::string& what) { fail(file, path + ":" + std::to_string(line) + ": " + what); };

    // One waypoint per data line; a first non-numeric line is a header.
    std::string text;
    int line = 0;
    bool firstDataLine = true;
    while (std::getline(in, text)) {
        ++line;
        const std::string trimmed = trim(text);
        if (trimmed.empty() || trimmed[0] == '#') continue;
        const std::vector<std::string> fields = splitFields(trimmed);
        double value[4];
        bool numeric = fields.size() == 4;
        for (size_t i = 0; numeric && i < 4; ++i) numeric = parseNumber(fields[i], value[i]);
        if (firstDataLine && !numeric) {
            bool anyNumber = false;
            double ignored;
            for (const std::string& f : fields) anyNumber = anyNumber || parseNumber(f, ignored);
            firstDataLine = false;
            if (!anyNumber) continue;  // a header such as "t,x,y,z"
        }
        firstDataLine = false;
        if (fields.size() != 4)
            failAt(line, "expected 4 comma-separated numbers t,x,y,z (s, mm), got " + std::to_string(fields.size()) + " fields");
        for (size_t i = 0; i < 4; ++i) {
            static const char* names[] = {"t", "x", "y", "z"};
            if (!parseNumber(fields[i], value[i])) failAt(line, std::string("field ") + names[i] + ": '" + fields[i] + "' is not a number");
            if (!std::isfinite(value[i])) failAt(line, std::string("field ") + names[i] + " is not finite");
        }
        if (!times_.empty() && !(value[0] > times_.back()))
            failAt(line, "time " + formatValue(value[0]) + " s is not after the previous waypoint's (" + formatValue(times_.back()) +
                             " s): times must increase strictly");
        times_.push_back(value[0]);
        points_.emplace_back(value[1], value[2], value[3]);
    }
    if (times_.empty()) fail(file, path + ": no waypoint (expected lines t,x,y,z)");
}

std::vector<Vec3> WaypointTrajectory::calcPositions(double time) const {
    // Hold the ends; in between, interpolate linearly in the segment [t_i, t_i+1] holding time.
    if (time <= times_.front()) return {points_.front()};
    if (time >= times_.back()) return {points_.back()};
    const size_t i = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), time) - times_.begin()) - 1;
    const double s = (time - times_[i]) / (times_[i + 1] - times_[i]);
    return {points_[i] + s * (points_[i + 1] - points_[i])};
}

}  // namespace soro
