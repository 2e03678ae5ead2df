// WriteState on a soft body (one row per mesh node) at the end of the run and every N samples;
// the rigid-body format with at="end"; the errors of the new attribute combinations.
#include "IoTestUtil.h"

#include "../multibody/CsvTable.h"

using namespace soro;
using namespace soro::test;

TEST(WriteState, SoftBodyAtTheEndOfTheRun) {
    auto dir = freshDirectory("csv-soft-end");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <WriteState filename="beam.csv" at="end"/>)");
    auto scene = Scene::loadText(xml, "beam.xml");
    Simulation simulation(*scene);
    runScene(simulation, 5, dir);
    const MechanicalObject& body = beamBody(*scene);
    const Eigen::VectorXd& x = body.getState(simulation.getState()).x;
    const Eigen::VectorXd& rest = body.getRestPositions();

    CsvTable csv = readCsv((dir / "beam.csv").string());
    EXPECT_EQ(csv.header, (std::vector<std::string>{"node", "x", "y", "z", "ux", "uy", "uz"}));
    ASSERT_EQ(static_cast<int>(csv.rows.size()), body.getNodeCount());
    for (int i = 0; i < body.getNodeCount(); ++i) {
        const auto& row = csv.rows[i];
        EXPECT_EQ(row[0], i);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(row[1 + a], x[3 * i + a]) << "node " << i;
            EXPECT_EQ(row[4 + a], x[3 * i + a] - rest[3 * i + a]) << "node " << i;
        }
    }
    // Loaded: the tip moved.
    double minUz = 0;
    for (const auto& row : csv.rows) minUz = std::min(minUz, row[6]);
    EXPECT_LT(minUz, -1e-6);
}

TEST(WriteState, SoftBodyEveryNSamples) {
    auto dir = freshDirectory("csv-soft-every");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <WriteState filename="beam.csv" every="3"/>)");
    auto scene = Scene::loadText(xml, "beam.xml");
    Simulation simulation(*scene);
    runScene(simulation, 7, dir / "out");
    const std::vector<Eigen::VectorXd> x = recordPositions(xml, 7, dir / "record");
    const MechanicalObject& body = beamBody(*scene);
    const int n = body.getNodeCount();

    CsvTable csv = readCsv((dir / "out" / "beam.csv").string());
    EXPECT_EQ(csv.header, (std::vector<std::string>{"sample", "time", "node", "x", "y", "z", "ux", "uy", "uz"}));
    // Samples 0, 3, 6: n rows each, nodes in mesh order.
    ASSERT_EQ(csv.rows.size(), 3u * n);
    for (size_t r = 0; r < csv.rows.size(); ++r) {
        const auto& row = csv.rows[r];
        const long k = 3 * static_cast<long>(r / n);
        const int i = static_cast<int>(r % n);
        EXPECT_EQ(row[0], k);
        EXPECT_NEAR(row[1], 0.01 * k, 1e-12);
        EXPECT_EQ(row[2], i);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(row[3 + a], x[k][3 * i + a]) << "sample " << k << " node " << i;
            EXPECT_EQ(row[6 + a], x[k][3 * i + a] - body.getRestPositions()[3 * i + a]);
        }
    }
}

TEST(WriteState, MappedPointsWithoutAConstraintSolverFollowTheirBody) {
    // A child node of points bound by a BarycentricMapping, no ConstraintSolver: the mapping is
    // applied before every output, so its WriteState writes where the body carried the points.
    // The points sit on mesh nodes 4 x 1 x 1 cells: (40, 10, 10) is a tip node, (20, 0, 0) a middle
    // one, so each written row must equal that node's row in the body's own file.
    auto dir = freshDirectory("csv-mapped");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <WriteState filename="beam.csv"/>
        <Node name="Points">
            <MechanicalObject name="points" position="40 10 10  20 0 0"/>
            <BarycentricMapping/>
            <WriteState filename="points.csv"/>
        </Node>)");
    auto scene = Scene::loadText(xml, "beam.xml");
    Simulation simulation(*scene);
    runScene(simulation, 6, dir);
    const CsvTable body = readCsv((dir / "beam.csv").string()), points = readCsv((dir / "points.csv").string());
    const MechanicalObject& beam = beamBody(*scene);
    const int n = beam.getNodeCount();
    auto nodeAt = [&](const fem::Vec3& p) {
        for (int i = 0; i < n; ++i)
            if ((beam.getRestPositions().segment<3>(3 * i) - p).norm() < 1e-9) return i;
        return -1;
    };
    const int nodes[2] = {nodeAt({40, 10, 10}), nodeAt({20, 0, 0})};
    ASSERT_GE(nodes[0], 0);
    ASSERT_GE(nodes[1], 0);
    ASSERT_EQ(points.rows.size(), 7u * 2);  // samples 0..6, two points each
    for (size_t r = 0; r < points.rows.size(); ++r) {
        const long k = static_cast<long>(r / 2);
        const auto& bodyRow = body.rows[static_cast<size_t>(k * n + nodes[r % 2])];
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(points.rows[r][3 + a], bodyRow[3 + a], 1e-9) << "sample " << k << " point " << r % 2;
    }
    // The tip moved under its load: the test would not see a point stuck at rest otherwise.
    EXPECT_LT(points.rows[points.rows.size() - 2][8], -1e-3);
}

TEST(WriteState, RigidBodiesAtTheEndWriteTheLastRow) {
    auto dir = freshDirectory("csv-rigid-end");
    auto scene = Scene::loadText(R"(<Node name="root" dt="0.01">
    <Node name="Pendulum">
        <RigidBody name="bob" mass="1" position="0 0 -500"/>
        <PinJoint name="hinge" child="@bob" location="0 0 500" axis="0 1 0" angle="5"/>
    </Node>
    <WriteState filename="all.csv"/>
    <WriteState filename="end.csv" at="end"/>
</Node>)",
                                 "pendulum.xml");
    Simulation simulation(*scene);
    runScene(simulation, 10, dir);
    CsvTable all = readCsv((dir / "all.csv").string()), end = readCsv((dir / "end.csv").string());
    EXPECT_EQ(end.header, all.header);
    EXPECT_EQ(all.header.front(), "time");
    ASSERT_EQ(all.rows.size(), 11u);
    ASSERT_EQ(end.rows.size(), 1u);
    EXPECT_EQ(end.rows[0], all.rows.back());
}

TEST(WriteState, EveryWithAtEndIsAnError) {
    const std::string xml = sceneXml("    <WriteState name=\"out\" at=\"end\" every=\"5\"/>\n");
    auto [line, column] = lineColumn(xml, "every=");
    expectSceneError(xml, line, column, "WriteState 'out': attribute 'every': has no effect with at=\"end\"");
}

TEST(WriteState, UnknownAtValueIsAnError) {
    const std::string xml = sceneXml("    <WriteState name=\"out\" at=\"last\"/>\n");
    auto [line, column] = lineColumn(xml, "at=");
    expectSceneError(xml, line, column, "WriteState 'out': attribute 'at'");
}

TEST(WriteState, EnergyOfASoftBodyIsAnError) {
    auto dir = freshDirectory("csv-soft-energy");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <WriteState name="out" energy="true"/>)");
    auto [line, column] = lineColumn(xml, "energy=");
    expectSceneError(xml, line, column, "WriteState 'out': attribute 'energy': applies to the rigid-body format only");
}

TEST(WriteState, TwoOutputsOfOneFileAreAnError) {
    // The same file by another spelling, then by default names: the second writer is the error,
    // pointing at its filename (or, not given, its element) and naming the first.
    const std::string xml = sceneXml("    <WriteState name=\"a\" filename=\"out.csv\"/>\n    <WriteState name=\"b\" filename=\"./out.csv\" at=\"end\"/>\n");
    auto [line, column] = lineColumn(xml, "filename=\"./out.csv\"");
    const auto [firstLine, firstColumn] = lineColumn(xml, "<WriteState name=\"a\"");
    expectSceneError(xml, line, column,
                     "WriteState 'b': attribute 'filename': writes './out.csv', as WriteState 'a' (bad.xml:" + std::to_string(firstLine) + ":" +
                         std::to_string(firstColumn) + ") does: two outputs in one file would corrupt each other; give one of them another filename");
    const std::string defaults = sceneXml("    <WriteState name=\"a\"/>\n    <WriteState name=\"b\" at=\"end\"/>\n");
    const auto [bLine, bColumn] = lineColumn(defaults, "<WriteState name=\"b\"");
    expectSceneError(defaults, bLine, bColumn, "WriteState 'b': attribute 'filename': writes 'state.csv', as WriteState 'a'");
}
