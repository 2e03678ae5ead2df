// The viewer's recording and page without a browser (docs/viewer.md): the surface extracted from
// tetrahedra, the frames recorded during a run against the run's states, and the messages of
// `soro view` on directories that cannot make a page. The browser tests are test_browser.py.
#include "../io/IoTestUtil.h"

#include "fem/BoxMesh.h"
#include "view/Page.h"
#include "view/Recording.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <fstream>
#include <map>

namespace soro::test {
namespace {

std::string assetsDirectory() { return std::string(SORO_BINARY_DIR) + "/share/soro/viewer"; }

TEST(ViewSurface, BoxSurfaceIsClosedOutwardAndHasTheBoxArea) {
    const fem::TetMesh mesh = fem::makeBoxMesh(Vec3(30, 20, 10), 3, 2, 1);
    Eigen::VectorXd x(3 * mesh.points.size());
    for (size_t i = 0; i < mesh.points.size(); ++i) x.segment<3>(3 * static_cast<Eigen::Index>(i)) = mesh.points[i];
    const TetSurface surface = calcTetSurface(mesh.tetrahedra, x);
    // Every node of a 4 x 3 x 2 grid is on the surface of a 3 x 2 x 1 box; each square face of
    // the box's 2 (3x2 + 3x1 + 2x1) = 22 is cut in two triangles.
    EXPECT_EQ(surface.nodes.size(), mesh.points.size());
    EXPECT_EQ(surface.triangles.size(), 44u);
    // Closed: each directed edge once, with its reverse once. Outward: the divergence theorem
    // gives the box's volume; the area is the box's.
    std::map<std::pair<int, int>, int> edges;
    double volume = 0, area = 0;
    for (const auto& t : surface.triangles) {
        for (int a = 0; a < 3; ++a) ++edges[{t[a], t[(a + 1) % 3]}];
        const Vec3 p0 = mesh.points[static_cast<size_t>(surface.nodes[static_cast<size_t>(t[0])])];
        const Vec3 p1 = mesh.points[static_cast<size_t>(surface.nodes[static_cast<size_t>(t[1])])];
        const Vec3 p2 = mesh.points[static_cast<size_t>(surface.nodes[static_cast<size_t>(t[2])])];
        volume += p0.dot(p1.cross(p2)) / 6;
        area += (p1 - p0).cross(p2 - p0).norm() / 2;
    }
    for (const auto& [edge, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    EXPECT_NEAR(volume, 30 * 20 * 10, 1e-9);
    EXPECT_NEAR(area, 2 * (30 * 20 + 30 * 10 + 20 * 10), 1e-9);
}

// A run of the beam with the recording: one frame per sample, the surface nodes where the run
// put them, the page with every frame.
TEST(ViewRecording, FramesAreTheRunsSurfacePositions) {
    const auto dir = freshDirectory("view_recording");
    const std::string xml = beamScene(writeBeamMesh(dir), "");
    // The run's positions x_0 ... x_5 (one-sample runs: the same trajectory).
    const std::vector<Eigen::VectorXd> x = recordPositions(xml, 5, dir / "reference");
    auto scene = Scene::loadText(xml, "beam.xml");
    ViewRecording recording(*scene);
    ASSERT_EQ(recording.getBodies().size(), 1u);
    const auto& body = recording.getBodies().front();
    EXPECT_EQ(body.name, "/Beam");
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 5;
    options.outputDirectory = (dir / "out").string();
    options.extraTasks = [&](const RunContext& context) {
        std::vector<std::unique_ptr<SampleTask>> tasks;
        tasks.push_back(recording.makeTask(context));
        return tasks;
    };
    simulation.run(options);

    std::ifstream in(dir / "out" / "view" / "frames.f32", std::ios::binary);
    std::vector<float> frames(static_cast<size_t>(6 * recording.getFrameFloats()));
    ASSERT_TRUE(in.read(reinterpret_cast<char*>(frames.data()), static_cast<std::streamsize>(4 * frames.size())));
    EXPECT_EQ(in.peek(), EOF);  // six frames, no more
    for (size_t k = 0; k < 6; ++k) {
        const float* frame = frames.data() + k * static_cast<size_t>(recording.getFrameFloats());
        EXPECT_FLOAT_EQ(frame[0], static_cast<float>(0.01 * static_cast<double>(k)));
        for (size_t i = 0; i < body.surface.nodes.size(); ++i)
            for (int a = 0; a < 3; ++a)
                EXPECT_FLOAT_EQ(frame[1 + 3 * i + static_cast<size_t>(a)], static_cast<float>(x[k][3 * body.surface.nodes[i] + a]));
    }
    // The tip load bends the beam: stress on the surface after the first sample.
    const float* last = frames.data() + 5 * static_cast<size_t>(recording.getFrameFloats());
    EXPECT_GT(*std::max_element(last + 1 + 3 * body.surface.nodes.size(), last + 1 + 4 * body.surface.nodes.size()), 0.0f);

    view::PageOptions page;
    page.outputDirectory = (dir / "out").string();
    page.assetsDirectory = assetsDirectory();
    const view::PageSummary written = view::writeViewerPage(page);
    EXPECT_EQ(written.frames, 6);
    EXPECT_EQ(written.pageFile, (dir / "out" / "view.html").string());
    EXPECT_NEAR(written.lastTime, 0.05, 1e-7);
    EXPECT_EQ(std::filesystem::file_size(written.pageFile), written.bytes);
    // With a stride: frames 0, 2, 4 and the last.
    page.stride = 2;
    EXPECT_EQ(view::writeViewerPage(page).frames, 4);
    page.stride = 4;
    EXPECT_EQ(view::writeViewerPage(page).frames, 3);  // 0, 4, 5

    // A run too long for one page: the message gives the directory and a stride.
    page.stride = 1;
    page.maxDataBytes = 1000;
    try {
        view::writeViewerPage(page);
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "out").string() + ": 6 frames are too many for one page"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--stride "), std::string::npos) << e.what();
    }
}

TEST(ViewPage, DirectoriesWithoutARecordingAreNamed) {
    const auto dir = freshDirectory("view_errors");
    view::PageOptions page;
    page.assetsDirectory = assetsDirectory();
    page.outputDirectory = (dir / "absent").string();
    EXPECT_THROW(
        {
            try {
                view::writeViewerPage(page);
            } catch (const std::runtime_error& e) {
                EXPECT_EQ(std::string(e.what()), (dir / "absent").string() + ": no such directory");
                throw;
            }
        },
        std::runtime_error);
    page.outputDirectory = dir.string();
    try {
        view::writeViewerPage(page);
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), dir.string() + ": no viewer recording (" + (dir / "view" / "recording.json").string() +
                                             " is missing): record a run with `soro run SCENE --output " + dir.string() + " --view`");
    }
    std::filesystem::create_directories(dir / "view");
    std::ofstream(dir / "view" / "recording.json") << "{\"format\": \"soro-view\", \"frameFloats\": 4}";
    std::ofstream(dir / "view" / "frames.f32") << "abc";  // less than a frame
    try {
        view::writeViewerPage(page);
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "view" / "frames.f32").string() + ": no complete frame");
    }
}

}  // namespace
}  // namespace soro::test
