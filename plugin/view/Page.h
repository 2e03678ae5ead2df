#pragma once
// `soro view DIR`: one self-contained HTML page of a recorded run (view/Recording.h), opened from
// disk (file://, no server, no network; docs/viewer.md). The page holds three.js (Debian's
// libjs-three, copied into the build at configure time), the viewer's script and the recording:
//   - the description (recording.json) and the frames' times;
//   - per soft body the surface nodes' positions of every kept frame, float32 (mm);
//   - per soft body the von Mises stress per surface node and frame, quantised to 8 bits over
//     [0, the largest value of the run] (kPa; the colour bar has 256 levels);
//   - the other channels of the frame (cables, effectors, goals, balls, rigid bodies), float32;
// each little-endian, encoded frame to frame (XOR with the previous frame, bytes grouped by rank,
// deflate: lossless; a still robot costs almost nothing) and base64. `stride` keeps every
// stride-th frame (and the last one).
#include <cstdint>
#include <string>

namespace soro::view {

struct PageOptions {
    std::string outputDirectory;  // the run's output directory, holding view/recording.json
    std::string pageFile;         // default <outputDirectory>/view.html
    long stride = 1;              // keep frames 0, stride, 2 stride, ... and the last
    // A page whose recording data would be larger before deflate (base64 of the float32 and
    // bytes) is not written: the error says so and gives the stride that fits.
    std::uint64_t maxDataBytes = 400000000;
    std::string assetsDirectory;  // three.min.js, OrbitControls.js, viewer.js, viewer.css
};

struct PageSummary {
    std::string pageFile;
    long recordedFrames = 0, frames = 0;  // in the recording, on the page
    std::uint64_t bytes = 0;              // of the page
    double firstTime = 0, lastTime = 0;   // s
};

// Writes the page; throws std::runtime_error naming the directory or file (no recording, a
// truncated or inconsistent one, too many frames for one page, an unwritable file).
PageSummary writeViewerPage(const PageOptions& options);

}  // namespace soro::view
