// BoxROI's tetrahedra (tetrahedraInROI, tetrahedronIndices, strict) against counts computed here
// from the positions: strict = all 4 nodes inside a box, strict="false" = the centroid inside
// (SOFA's documented rule), on a generated grid and on the SoftRobots PneuNet finger mesh.
#include "../core/SceneTestUtil.h"

#include "io/GridMesh.h"
#include "mesh/MeshReader.h"
#include "softbody/BoundaryConditions.h"

#include <iostream>

using namespace soro;
using namespace soro::test;

namespace {

using Box = std::array<double, 6>;

bool inside(const Vec3& p, const Box& b) {
    return p.x() >= b[0] && p.y() >= b[1] && p.z() >= b[2] && p.x() <= b[3] && p.y() <= b[4] && p.z() <= b[5];
}
bool insideAny(const Vec3& p, const std::vector<Box>& boxes) {
    return std::any_of(boxes.begin(), boxes.end(), [&p](const Box& b) { return inside(p, b); });
}

enum class Rule { AllNodes, Centroid, AnyNode };

// Indices of the tetrahedra selected by `rule`, computed directly from the positions.
std::vector<int> selectTetrahedra(const std::vector<Vec3>& p, const std::vector<fem::Tet>& tets, const std::vector<Box>& boxes, Rule rule) {
    std::vector<int> selected;
    for (size_t e = 0; e < tets.size(); ++e) {
        const fem::Tet& t = tets[e];
        int in = 0;
        for (int a : t) in += insideAny(p[a], boxes);
        const Vec3 c = (p[t[0]] + p[t[1]] + p[t[2]] + p[t[3]]) / 4.0;
        const bool take = rule == Rule::AllNodes ? in == 4 : rule == Rule::AnyNode ? in > 0 : insideAny(c, boxes);
        if (take) selected.push_back(static_cast<int>(e));
    }
    return selected;
}

BoxROI& boxNamed(Scene& scene, const std::string& path) { return dynamic_cast<BoxROI&>(*scene.findComponent(path)); }

// tetrahedraInROI holds the tetrahedra listed by tetrahedronIndices, in that order.
void expectConsistent(const BoxROI& box, const std::vector<fem::Tet>& tets) {
    const auto& indices = box.tetrahedronIndices.get();
    const auto& corners = box.tetrahedraInROI.get();
    ASSERT_EQ(corners.size(), 4 * indices.size());
    for (size_t i = 0; i < indices.size(); ++i)
        for (int a = 0; a < 4; ++a) EXPECT_EQ(corners[4 * i + a], tets[static_cast<size_t>(indices[i])][a]) << "tetrahedron " << i;
}

}  // namespace

TEST(BoxROI, TetrahedraStrictAndCentroidOnAGrid) {
    // A 4 x 3 x 2 mm grid of 1 mm cells (144 tetrahedra); the box cuts through cells on every axis.
    const Box cut{0.5, 0.4, -1, 2.5, 2.2, 1.3};
    const std::string xml = sceneXml(R"(    <Node name="Body">
        <GridMesh name="grid" max="4 3 2" n="4 3 2"/>
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <BoxROI name="default" box="0.5 0.4 -1 2.5 2.2 1.3"/>
        <BoxROI name="strict" box="0.5 0.4 -1 2.5 2.2 1.3" strict="true"/>
        <BoxROI name="centroid" box="0.5 0.4 -1 2.5 2.2 1.3" strict="false"/>
        <BoxROI name="halves" box="0.5 0.4 -1 1.5 2.2 1.3  1.5 0.4 -1 2.5 2.2 1.3"/>
    </Node>
)");
    auto scene = Scene::loadText(xml, "grid.xml");
    const auto& grid = dynamic_cast<const GridMesh&>(*scene->findComponent("Body/grid"));
    const std::vector<Vec3>& p = grid.getPositions();
    const std::vector<fem::Tet>& tets = grid.getTetrahedra();
    ASSERT_EQ(tets.size(), 144u);

    const std::vector<int> allNodes = selectTetrahedra(p, tets, {cut}, Rule::AllNodes);
    const std::vector<int> centroid = selectTetrahedra(p, tets, {cut}, Rule::Centroid);
    // The box cuts cells, so the rules differ (and select something).
    EXPECT_GT(allNodes.size(), 0u);
    EXPECT_GT(centroid.size(), allNodes.size());
    EXPECT_EQ(boxNamed(*scene, "Body/strict").tetrahedronIndices.get(), allNodes);
    EXPECT_EQ(boxNamed(*scene, "Body/default").tetrahedronIndices.get(), allNodes);  // strict="true" by default
    EXPECT_EQ(boxNamed(*scene, "Body/centroid").tetrahedronIndices.get(), centroid);
    // Two boxes whose union is the first: a tetrahedron with its nodes spread over both is inside.
    EXPECT_EQ(boxNamed(*scene, "Body/halves").tetrahedronIndices.get(), allNodes);
    for (const char* name : {"Body/default", "Body/strict", "Body/centroid", "Body/halves"}) {
        SCOPED_TRACE(name);
        expectConsistent(boxNamed(*scene, name), tets);
    }
    // The points are those of `indices` whatever strict says.
    EXPECT_EQ(boxNamed(*scene, "Body/strict").indices.get(), boxNamed(*scene, "Body/centroid").indices.get());
}

TEST(BoxROI, PointsWithoutTetrahedraKeepWorking) {
    // A MechanicalObject on a point list, no mesh: the points are selected, the tetrahedra are none.
    auto scene = Scene::loadText(sceneXml(R"(    <Node name="Points">
        <MechanicalObject name="dofs" position="0 0 0  1 0 0  2 0 0  3 0 0"/>
        <BoxROI name="box" box="0.5 -1 -1 2.5 1 1"/>
    </Node>
)"),
                                 "points.xml");
    const BoxROI& box = boxNamed(*scene, "Points/box");
    EXPECT_EQ(box.indices.get(), (std::vector<int>{1, 2}));
    EXPECT_TRUE(box.tetrahedraInROI.get().empty());
    EXPECT_TRUE(box.tetrahedronIndices.get().empty());
    EXPECT_NE(box.explainNoTetrahedra().find("has no tetrahedra to select from"), std::string::npos) << box.explainNoTetrahedra();
}

TEST(BoxROI, PneuNetStiffLayerCounts) {
    // The stiffer layer of the SoftRobots PneunetGripper tutorial: the box (-100, 22.5, -8)-(-19, 28, 8)
    // with strict="false" (../shared/data/softrobots-pneunet/README.md). The mesh is used as read
    // (no transform in the tutorial).
    const std::string mesh = std::string(SORO_SHARED_DIR) + "/data/softrobots-pneunet/pneunetCutCoarse.vtk";
    if (!std::filesystem::exists(mesh)) GTEST_SKIP() << "PneuNet mesh not present: " << mesh;
    const std::string box = "-100 22.5 -8 -19 28 8";
    auto scene = Scene::loadText(sceneXml(R"(    <Node name="finger">
        <MeshVTKLoader name="loader" filename=")" + mesh + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <BoxROI name="centroid" box=")" + box + R"(" strict="false"/>
        <BoxROI name="strict" box=")" + box + R"(" strict="true"/>
    </Node>
)"),
                                 "pneunet.xml");
    // The independent computation, on the file as soro's reader gives it.
    const mesh::VolumeMesh read = mesh::readMesh(mesh);
    ASSERT_EQ(read.points.size(), 376u);
    const std::vector<Box> boxes{{-100, 22.5, -8, -19, 28, 8}};
    const std::vector<int> centroid = selectTetrahedra(read.points, read.tetrahedra, boxes, Rule::Centroid);
    const std::vector<int> allNodes = selectTetrahedra(read.points, read.tetrahedra, boxes, Rule::AllNodes);
    const std::vector<int> anyNode = selectTetrahedra(read.points, read.tetrahedra, boxes, Rule::AnyNode);
    EXPECT_EQ(boxNamed(*scene, "finger/centroid").tetrahedronIndices.get(), centroid);
    EXPECT_EQ(boxNamed(*scene, "finger/strict").tetrahedronIndices.get(), allNodes);
    expectConsistent(boxNamed(*scene, "finger/centroid"), read.tetrahedra);
    expectConsistent(boxNamed(*scene, "finger/strict"), read.tetrahedra);
    // All nodes inside => centroid inside (a box is convex), and => some node inside; a centroid
    // inside needs no node inside. On this coarse mesh the box (z in [-8, 8]) holds no node at all:
    // the nodes at its x and y lie on the finger's faces z = -10 and z = 10, and the layer's
    // tetrahedra straddle the box, so strict="true" selects none and only the centroid rule works.
    EXPECT_LE(allNodes.size(), centroid.size());
    EXPECT_LE(allNodes.size(), anyNode.size());
    EXPECT_GT(centroid.size(), 0u);
    EXPECT_TRUE(boxNamed(*scene, "finger/centroid").indices.get().empty());
    std::cout << "PneuNet layer box, of " << read.tetrahedra.size() << " tetrahedra: strict=false (centroid) " << centroid.size()
              << ", strict=true (all 4 nodes) " << allNodes.size() << ", any node inside " << anyNode.size() << "\n";
    RecordProperty("centroid", static_cast<int>(centroid.size()));
    RecordProperty("allNodes", static_cast<int>(allNodes.size()));
    RecordProperty("anyNode", static_cast<int>(anyNode.size()));
}
