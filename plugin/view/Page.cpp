#include "view/Page.h"

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace soro::view {

namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string() + " (" + what + ")");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void appendBase64(std::string& out, const void* data, size_t size) {
    static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* p = static_cast<const unsigned char*>(data);
    out.reserve(out.size() + 4 * ((size + 2) / 3));
    size_t i = 0;
    for (; i + 2 < size; i += 3) {
        const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
        out += kDigits[v >> 18];
        out += kDigits[(v >> 12) & 63];
        out += kDigits[(v >> 6) & 63];
        out += kDigits[v & 63];
    }
    if (i < size) {
        const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
        out += kDigits[v >> 18];
        out += kDigits[(v >> 12) & 63];
        out += i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
        out += '=';
    }
}

// A block of frames, `width` values of 4 bytes (float32) or 1 byte (uint8) per frame, encoded
// for size (the page's parse time grows with it): each value XORed with the same value of the
// previous frame (a still part of the robot gives zeros), the bytes regrouped by their rank in the
// value (the sign and exponent bytes change least), then deflated (zlib). The page undoes the
// three steps (viewer.js, decodeBlock). Lossless: the page's float32 are the recording's.
std::string encodeBlock(const void* data, size_t frames, size_t width, size_t valueBytes) {
    const auto* in = static_cast<const unsigned char*>(data);
    const size_t rowBytes = width * valueBytes, total = frames * rowBytes;
    std::vector<unsigned char> planes(total);
    for (size_t k = 0; k < frames; ++k)
        for (size_t i = 0; i < width; ++i)
            for (size_t b = 0; b < valueBytes; ++b) {
                const size_t at = k * rowBytes + i * valueBytes + b;
                const unsigned char v = k ? static_cast<unsigned char>(in[at] ^ in[at - rowBytes]) : in[at];
                planes[b * frames * width + k * width + i] = v;
            }
    uLongf size = compressBound(static_cast<uLong>(total));
    std::string out(size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, planes.data(), static_cast<uLong>(total), 6) != Z_OK)
        throw std::runtime_error("viewer page: deflate failed");
    out.resize(size);
    return out;
}

// A <script> holding an encoded block in base64, read by the page by its id.
void appendDataScript(std::string& page, const std::string& id, const std::string& block, size_t frames, size_t width,
                      size_t valueBytes) {
    page += "<script type=\"application/octet-stream\" id=\"" + id + "\" data-frames=\"" + std::to_string(frames) +
            "\" data-width=\"" + std::to_string(width) + "\" data-bytes=\"" + std::to_string(valueBytes) + "\">";
    appendBase64(page, block.data(), block.size());
    page += "</script>\n";
}

// Text safe inside a <script> element: no "</" sequence.
std::string scriptSafe(std::string text) {
    for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at)) text.replace(at, 2, "<\\/");
    return text;
}

}  // namespace

PageSummary writeViewerPage(const PageOptions& options) {
    const fs::path dir(options.outputDirectory);
    const fs::path descriptionPath = dir / "view" / "recording.json";
    const fs::path framesPath = dir / "view" / "frames.f32";
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": no such directory");
    if (!fs::exists(descriptionPath))
        throw std::runtime_error(dir.string() + ": no viewer recording (" + descriptionPath.string() +
                                 " is missing): record a run with `soro run SCENE --output " + dir.string() + " --view`");
    if (options.stride < 1) throw std::runtime_error("--stride must be at least 1");

    nlohmann::json description;
    try {
        description = nlohmann::json::parse(readFile(descriptionPath, "the viewer recording's description"));
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(descriptionPath.string() + ": not a viewer recording: " + e.what());
    }
    if (description.value("format", "") != "soro-view" || !description.contains("frameFloats"))
        throw std::runtime_error(descriptionPath.string() + ": not a viewer recording (expected \"format\": \"soro-view\")");
    const size_t frameFloats = description["frameFloats"].get<size_t>();
    if (!fs::exists(framesPath)) throw std::runtime_error(framesPath.string() + ": missing (the recording has no frame)");
    const size_t frameBytes = 4 * frameFloats;
    const std::uintmax_t fileBytes = fs::file_size(framesPath);
    const long recorded = static_cast<long>(fileBytes / frameBytes);  // a cut last frame (a killed run) is dropped
    if (recorded == 0) throw std::runtime_error(framesPath.string() + ": no complete frame");

    // The kept frames.
    std::vector<long> kept;
    for (long k = 0; k < recorded; k += options.stride) kept.push_back(k);
    if (kept.back() != recorded - 1) kept.push_back(recorded - 1);
    const auto frames = static_cast<long>(kept.size());

    // The frame's channels: bodies (positions, stress), then the rest.
    struct BodyLayout {
        size_t nodes;
        size_t offset;  // of its positions in the frame; stress after them
    };
    std::vector<BodyLayout> bodies;
    size_t offset = 1;
    for (const auto& b : description["bodies"]) {
        const size_t n = b["nodes"].size();
        bodies.push_back({n, offset});
        offset += 4 * n;
    }
    const size_t restOffset = offset, restFloats = frameFloats - offset;
    if (offset > frameFloats) throw std::runtime_error(descriptionPath.string() + ": inconsistent frame size");

    // The size check, before reading the frames.
    std::uint64_t dataBytes = static_cast<std::uint64_t>(frames) * 4;
    for (const BodyLayout& b : bodies) dataBytes += static_cast<std::uint64_t>(frames) * (12 * b.nodes + b.nodes);
    dataBytes += static_cast<std::uint64_t>(frames) * 4 * restFloats;
    dataBytes = dataBytes * 4 / 3;  // base64, before deflate: the page's largest size
    if (dataBytes > options.maxDataBytes) {
        const long fit = static_cast<long>(std::ceil(static_cast<double>(dataBytes) / static_cast<double>(options.maxDataBytes) *
                                                     static_cast<double>(options.stride)));
        char sizes[128];
        std::snprintf(sizes, sizeof sizes, "%.1f MB of data, the limit is %.1f MB", static_cast<double>(dataBytes) / 1e6,
                      static_cast<double>(options.maxDataBytes) / 1e6);
        throw std::runtime_error(dir.string() + ": " + std::to_string(recorded) + " frames are too many for one page (" + sizes +
                                 "): keep every N-th frame with --stride " + std::to_string(fit) + " (or more)");
    }

    // Read the kept frames and split them by channel.
    std::ifstream in(framesPath, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + framesPath.string());
    std::vector<float> frame(frameFloats), times;
    std::vector<std::vector<float>> positions(bodies.size()), stress(bodies.size());
    std::vector<float> rest;
    for (long k : kept) {
        in.seekg(static_cast<std::streamoff>(k) * static_cast<std::streamoff>(frameBytes));
        if (!in.read(reinterpret_cast<char*>(frame.data()), static_cast<std::streamsize>(frameBytes)))
            throw std::runtime_error("cannot read frame " + std::to_string(k) + " of " + framesPath.string());
        times.push_back(frame[0]);
        for (size_t b = 0; b < bodies.size(); ++b) {
            const float* p = frame.data() + bodies[b].offset;
            positions[b].insert(positions[b].end(), p, p + 3 * bodies[b].nodes);
            stress[b].insert(stress[b].end(), p + 3 * bodies[b].nodes, p + 4 * bodies[b].nodes);
        }
        rest.insert(rest.end(), frame.data() + restOffset, frame.data() + frameFloats);
    }

    // The page: style, three.js, the data, the viewer.
    const fs::path assets(options.assetsDirectory);
    nlohmann::json meta = description;
    meta["frames"] = frames;
    meta["recordedFrames"] = recorded;
    meta["stride"] = options.stride;
    meta["restFloats"] = restFloats;
    nlohmann::json stressMax = nlohmann::json::array();
    std::string page;
    page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>soro view: " +
            scriptSafe(description.value("scene", "run")) + "</title>\n<style>\n" + readFile(assets / "viewer.css", "viewer asset") +
            "</style>\n</head>\n<body>\n"
            "<script>window.soroErrors = []; window.addEventListener('error', function (e) { window.soroErrors.push(e.message); });</script>\n";
    const size_t n = static_cast<size_t>(frames);
    appendDataScript(page, "soro-times", encodeBlock(times.data(), n, 1, 4), n, 1, 4);
    for (size_t b = 0; b < bodies.size(); ++b) {
        appendDataScript(page, "soro-positions-" + std::to_string(b), encodeBlock(positions[b].data(), n, 3 * bodies[b].nodes, 4), n,
                         3 * bodies[b].nodes, 4);
        // von Mises: 8 bits over [0, max].
        float top = 0;
        for (float s : stress[b])
            if (std::isfinite(s)) top = std::max(top, s);
        std::vector<std::uint8_t> quantised(stress[b].size());
        for (size_t i = 0; i < stress[b].size(); ++i)
            quantised[i] = top > 0 && std::isfinite(stress[b][i])
                               ? static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(stress[b][i] / top, 0.0f, 1.0f)))
                               : 0;
        stressMax.push_back(top);
        appendDataScript(page, "soro-stress-" + std::to_string(b), encodeBlock(quantised.data(), n, bodies[b].nodes, 1), n,
                         bodies[b].nodes, 1);
    }
    appendDataScript(page, "soro-rest", encodeBlock(rest.data(), n, restFloats, 4), n, restFloats, 4);
    meta["stressMax"] = stressMax;
    page += "<script type=\"application/json\" id=\"soro-meta\">" + scriptSafe(meta.dump()) + "</script>\n";
    page += "<script>\n" + readFile(assets / "three.min.js", "three.js, from Debian's libjs-three") + "\n</script>\n";
    page += "<script>\n" + readFile(assets / "OrbitControls.js", "three.js OrbitControls, from Debian's libjs-three") + "\n</script>\n";
    page += "<script>\n" + readFile(assets / "viewer.js", "viewer asset") + "\n</script>\n</body>\n</html>\n";

    PageSummary summary;
    summary.pageFile = options.pageFile.empty() ? (dir / "view.html").string() : options.pageFile;
    const std::string temporary = summary.pageFile + ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary);
        out.write(page.data(), static_cast<std::streamsize>(page.size()));
        if (!out.flush()) throw std::runtime_error("cannot write " + temporary);
    }
    fs::rename(temporary, summary.pageFile);
    summary.recordedFrames = recorded;
    summary.frames = frames;
    summary.bytes = page.size();
    summary.firstTime = times.front();
    summary.lastTime = times.back();
    return summary;
}

}  // namespace soro::view
