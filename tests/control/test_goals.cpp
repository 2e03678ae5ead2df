// The goals of the controllers: CircleTrajectory positions, WaypointTrajectory interpolation and
// its CSV errors (file and line of the CSV, at the XML attribute), EffectorGoal.
#include "../core/SceneTestUtil.h"

#include "control/CircleTrajectory.h"
#include "control/EffectorGoal.h"
#include "control/WaypointTrajectory.h"

#include <cmath>

using namespace soro;
using namespace soro::test;

namespace {

template <class T>
const T& goalIn(const Scene& scene, const std::string& path) {
    auto* g = dynamic_cast<const T*>(scene.findComponent(path));
    if (!g) throw std::runtime_error("no goal " + path);
    return *g;
}

void expectPoint(const std::vector<Vec3>& p, const Vec3& expected, double tolerance = 1e-12) {
    ASSERT_EQ(p.size(), 1u);
    EXPECT_LT((p[0] - expected).norm(), tolerance) << p[0].transpose() << " vs " << expected.transpose();
}

// A scene with one waypoint goal reading `csv`, written to a fresh file.
std::string waypointScene(const std::string& csv, std::filesystem::path& file) {
    file = freshDirectory("waypoints") / "waypoints.csv";
    writeFile(file, csv);
    return sceneXml("    <WaypointTrajectory name=\"path\" file=\"" + file.string() + "\"/>\n");
}

}  // namespace

TEST(Goals, CircleTrajectory) {
    auto scene = Scene::loadText(sceneXml(R"(    <CircleTrajectory name="c" center="1 2 3" radius="2" period="4" plane="xy"/>
    <CircleTrajectory name="paper" center="2 -122 150" radius="20" period="31.41592653589793" plane="yx"/>
    <CircleTrajectory name="z" center="0 0 0" radius="1" period="2" plane="zx" phase="1.5707963267948966"/>
)"),
                                 "circle.xml");
    const auto& c = goalIn<CircleTrajectory>(*scene, "c");
    expectPoint(c.calcPositions(0), Vec3(3, 2, 3));
    expectPoint(c.calcPositions(1), Vec3(1, 4, 3));   // a quarter turn: toward +y
    expectPoint(c.calcPositions(2), Vec3(-1, 2, 3));
    expectPoint(c.calcPositions(4), Vec3(3, 2, 3), 1e-12);
    // The paper's tracking goal [2 + 20 sin(t/5), -122 + 20 cos(t/5), 150] mm.
    const auto& paper = goalIn<CircleTrajectory>(*scene, "paper");
    for (double t : {0.0, 1.3, 7.0, 20.0}) expectPoint(paper.calcPositions(t), Vec3(2 + 20 * std::sin(t / 5), -122 + 20 * std::cos(t / 5), 150), 1e-11);
    // zx with a quarter-turn phase starts on +x.
    expectPoint(goalIn<CircleTrajectory>(*scene, "z").calcPositions(0), Vec3(1, 0, 0));
    EXPECT_EQ(c.getPointCount(), 1);
}

TEST(Goals, WaypointInterpolation) {
    std::filesystem::path file;
    auto scene = Scene::loadText(waypointScene("# a comment\nt,x,y,z\n\n0.5, 0,0,0\n1.5,10,-2,4\n2.5,10,-2,14\n", file), "wp.xml");
    const auto& w = goalIn<WaypointTrajectory>(*scene, "path");
    ASSERT_EQ(w.getTimes().size(), 3u);
    expectPoint(w.calcPositions(0.0), Vec3(0, 0, 0));  // before the first: held
    expectPoint(w.calcPositions(0.5), Vec3(0, 0, 0));
    expectPoint(w.calcPositions(1.0), Vec3(5, -1, 2));
    expectPoint(w.calcPositions(1.25), Vec3(7.5, -1.5, 3));
    expectPoint(w.calcPositions(1.5), Vec3(10, -2, 4));
    expectPoint(w.calcPositions(2.4), Vec3(10, -2, 13));
    expectPoint(w.calcPositions(9.0), Vec3(10, -2, 14));  // after the last: held
}

TEST(Goals, WaypointWithoutHeaderAndOnePoint) {
    std::filesystem::path file;
    auto scene = Scene::loadText(waypointScene("0,1,2,3\n", file), "wp.xml");
    const auto& w = goalIn<WaypointTrajectory>(*scene, "path");
    expectPoint(w.calcPositions(-1), Vec3(1, 2, 3));
    expectPoint(w.calcPositions(5), Vec3(1, 2, 3));
}

TEST(Goals, BadWaypointFiles) {
    // Each error is at the XML attribute 'file' (line 2), and names the CSV file and line.
    const std::string element = "    <WaypointTrajectory name=\"path\" file=\"";
    const int column = col(element, "file=");
    struct Case {
        std::string csv, fragment;
    } cases[] = {
        {"t,x,y,z\n0,1,2,3\n1,1,2\n", ":3: expected 4 comma-separated numbers t,x,y,z (s, mm), got 3 fields"},
        {"0,1,2,3\n1,1,two,3\n", ":2: field y: 'two' is not a number"},
        {"0,1,2,3\n1,1,2,3\n1,1,2,4\n", ":3: time 1 s is not after the previous waypoint's (1 s): times must increase strictly"},
        {"0,1,2,3\n1,1,2,3,4\n", ":2: expected 4 comma-separated numbers t,x,y,z (s, mm), got 5 fields"},
        {"0,1,2,inf\n", ":1: field z is not finite"},
        {"# only a comment\nt,x,y,z\n", ": no waypoint (expected lines t,x,y,z)"},
        {"t,x,y,z\nnope\n", ":2: expected 4 comma-separated numbers"},
    };
    for (const Case& c : cases) {
        std::filesystem::path file;
        const std::string xml = waypointScene(c.csv, file);
        expectSceneError(xml, 2, column, file.string() + c.fragment);
        expectSceneError(xml, 2, column, "WaypointTrajectory 'path': attribute 'file'");
    }
    // A missing file.
    expectSceneError(sceneXml(element + "/nonexistent/waypoints.csv\"/>\n"), 2, column, "cannot open '/nonexistent/waypoints.csv'");
}

TEST(Goals, RelativeWaypointFileIsRelativeToTheScene) {
    const auto dir = freshDirectory("waypoints-relative");
    writeFile(dir / "path.csv", "0,1,1,1\n1,3,3,3\n");
    writeFile(dir / "scene.xml", sceneXml("    <WaypointTrajectory name=\"path\" file=\"path.csv\"/>\n"));
    auto scene = Scene::loadFile((dir / "scene.xml").string());
    expectPoint(goalIn<WaypointTrajectory>(*scene, "path").calcPositions(0.5), Vec3(2, 2, 2));
}

TEST(Goals, EffectorGoal) {
    auto scene = Scene::loadText(sceneXml("    <EffectorGoal name=\"g\" position=\"1 2 3  4 5 6\"/>\n"), "goal.xml");
    const auto& g = goalIn<EffectorGoal>(*scene, "g");
    EXPECT_EQ(g.getPointCount(), 2);
    EXPECT_EQ(g.calcPositions(7.0)[1], Vec3(4, 5, 6));
    expectSceneError(sceneXml("    <EffectorGoal name=\"g\"/>\n"), 2, 5, "position");
}
