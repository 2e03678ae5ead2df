// The catalogue of bad soft-body scenes: each stops the load with a message naming the file, the
// line and the column of the offending element or attribute (expected columns found in the test's
// own text, as in tests/core/test_diagnostics.cpp). Meshes are written to a fresh directory.
#include "../core/SceneTestUtil.h"
#include "SoftTestUtil.h"

#include "core/Component.h"
#include "softbody/MeshSource.h"

#include <Eigen/Geometry>

using namespace soro;
using namespace soro::test;

namespace {

// A 2 x 1 x 1 mm box, 2 x 1 x 1 cells: 12 nodes, 12 tetrahedra.
const std::string& boxMesh() {
    static const std::string path = [] {
        auto p = freshDirectory("softbody-diagnostics") / "box.vtk";
        writeBoxVtk(p.string(), fem::Vec3(2, 1, 1), 2, 1, 1);
        return p.string();
    }();
    return path;
}

// One tetrahedron written with nodes 1 and 2 swapped: negative volume (-1/6 mm^3).
const std::string& invertedMesh() {
    static const std::string path = [] {
        auto p = freshDirectory("softbody-diagnostics-inverted") / "inverted.vtk";
        writeFile(p, "# vtk DataFile Version 3.0\ninverted\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
                     "0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 2 1 3\nCELL_TYPES 1\n10\n");
        return p.string();
    }();
    return path;
}

// A soft-body node: loader, topology and MechanicalObject on lines 3-5, then `lines` from line 6.
std::string softScene(const std::vector<std::string>& lines, const std::string& mesh = boxMesh()) {
    std::string body = "    <Node name=\"Beam\">\n"
                       "        <MeshLoader name=\"loader\" filename=\"" + mesh + "\"/>\n"
                       "        <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
                       "        <MechanicalObject name=\"dofs\" src=\"@loader\"/>\n";
    for (const auto& l : lines) body += l + "\n";
    body += "    </Node>\n";
    return sceneXml(body);
}

const std::string kFem = R"(        <TetrahedronFEMForceField name="fem" youngModulus="150" poissonRatio="0.45"/>)";

}  // namespace

TEST(SoftBodyDiagnostics, PoissonRatioOneHalf) {
    std::string fem = R"(        <TetrahedronFEMForceField name="fem" youngModulus="150" poissonRatio="0.5"/>)";
    expectSceneError(softScene({fem}), 6, col(fem, "poissonRatio"),
                     "TetrahedronFEMForceField 'fem': attribute 'poissonRatio': expected a value < 0.5, got 0.5");
}

TEST(SoftBodyDiagnostics, FormulationWithSmallMethod) {
    std::string fem = R"(        <TetrahedronFEMForceField name="fem" method="small" formulation="energy" youngModulus="150"/>)";
    expectSceneError(softScene({fem}), 6, col(fem, "formulation"),
                     "TetrahedronFEMForceField 'fem': attribute 'formulation': method=\"small\" has no corotational "
                     "formulation: remove formulation=\"energy\" or use method=\"large\" or \"polar\"");
}

TEST(SoftBodyDiagnostics, FormulationMisspelled) {
    std::string fem = R"(        <TetrahedronFEMForceField name="fem" formulation="energie" youngModulus="150"/>)";
    expectSceneError(softScene({fem}), 6, col(fem, "formulation"),
                     "TetrahedronFEMForceField 'fem': attribute 'formulation': expected one of sofa, energy, got 'energie' "
                     "(did you mean 'energy'?)");
}

TEST(SoftBodyDiagnostics, YoungModulusMissing) {
    std::string fem = R"(        <TetrahedronFEMForceField name="fem" poissonRatio="0.45"/>)";
    expectSceneError(softScene({fem}), 6, col(fem, "<TetrahedronFEMForceField"),
                     "TetrahedronFEMForceField 'fem': missing required attribute 'youngModulus'");
}

TEST(SoftBodyDiagnostics, YoungModulusWrongCountPerElement) {
    std::string fem = R"(        <TetrahedronFEMForceField name="fem" youngModulus="150 160 170" poissonRatio="0.45"/>)";
    expectSceneError(softScene({fem}), 6, col(fem, "youngModulus"),
                     "TetrahedronFEMForceField 'fem': attribute 'youngModulus': expected 1 value or one per tetrahedron (12), got 3");
}

TEST(SoftBodyDiagnostics, HyperelasticYoungModulusWrongCount) {
    std::string fem = R"(        <TetrahedronHyperelasticFEMForceField name="fem" youngModulus="150 160" poissonRatio="0.45"/>)";
    expectSceneError(softScene({fem}), 6, col(fem, "youngModulus"),
                     "TetrahedronHyperelasticFEMForceField 'fem': attribute 'youngModulus': expected 1 value or one per tetrahedron (12), got 2");
}

TEST(SoftBodyDiagnostics, MeshFileMissing) {
    std::string missing = (freshDirectory("softbody-diagnostics-missing") / "nowhere.msh").string();
    std::string xml = softScene({kFem}, missing);
    std::string loader = "        <MeshLoader name=\"loader\" filename=\"" + missing + "\"/>";
    expectSceneError(xml, 3, col(loader, "filename"), "MeshLoader 'loader': attribute 'filename': " + missing + ": cannot open the file: no such file");
}

TEST(SoftBodyDiagnostics, InvertedTetrahedron) {
    std::string loader = "        <MeshLoader name=\"loader\" filename=\"" + invertedMesh() + "\"/>";
    expectSceneError(softScene({kFem}, invertedMesh()), 3, col(loader, "filename"),
                     "MeshLoader 'loader': attribute 'filename': " + invertedMesh() +
                         ": tetrahedron 0 (nodes 0 2 1 3) is inverted (volume -0.166667 mm^3); set reorient=\"true\" to fix it");
}

TEST(SoftBodyDiagnostics, InvertedTetrahedronReoriented) {
    std::string xml = sceneXml("    <Node name=\"Beam\">\n"
                               "        <MeshLoader name=\"loader\" filename=\"" + invertedMesh() + "\" reorient=\"true\"/>\n"
                               "        <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
                               "        <MechanicalObject name=\"dofs\" src=\"@loader\"/>\n" + kFem + "\n    </Node>\n");
    std::unique_ptr<Scene> scene;
    ASSERT_NO_THROW(scene = Scene::loadText(xml, "good.xml"));
    const auto* mesh = dynamic_cast<const MeshSource*>(scene->findComponent("Beam/topology"));
    ASSERT_NE(mesh, nullptr);
    ASSERT_EQ(mesh->getTetrahedra().size(), 1u);
    // Positively oriented now: (p1-p0).((p2-p0)x(p3-p0)) > 0.
    const auto& p = mesh->getPositions();
    const auto& t = mesh->getTetrahedra()[0];
    EXPECT_GT((p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])), 0.0);
}

TEST(SoftBodyDiagnostics, FixedConstraintIndexOutOfRange) {
    std::string fixed = R"(        <FixedConstraint name="fixed" indices="0 1 12"/>)";
    expectSceneError(softScene({kFem, fixed}), 7, col(fixed, "indices"),
                     "FixedConstraint 'fixed': attribute 'indices': index 12 is out of range (the body has 12 nodes)");
}

TEST(SoftBodyDiagnostics, BoxRoiFiveNumbers) {
    std::string box = R"(        <BoxROI name="clamp" box="0 0 0 1 1"/>)";
    expectSceneError(softScene({kFem, box}), 7, col(box, "box="),
                     "BoxROI 'clamp': attribute 'box': expected 6 numbers per box (xmin ymin zmin xmax ymax zmax), got 5");
}

TEST(SoftBodyDiagnostics, BoxRoiMinGreaterThanMax) {
    std::string box = R"(        <BoxROI name="clamp" box="0 0 0 1 -1 1"/>)";
    expectSceneError(softScene({kFem, box}), 7, col(box, "box="), "BoxROI 'clamp': attribute 'box': box 0: min 0 > max -1 along y");
}

TEST(SoftBodyDiagnostics, ConstantForceFieldForcesAndTotalForce) {
    std::string load = R"(        <ConstantForceField name="load" indices="1" forces="0 0 -1" totalForce="0 0 -1"/>)";
    expectSceneError(softScene({kFem, load}), 7, col(load, "<ConstantForceField"),
                     "ConstantForceField 'load': give exactly one of forces and totalForce");
}

TEST(SoftBodyDiagnostics, ForceFieldWithoutMechanicalObject) {
    std::string fem = R"(        <TetrahedronFEMForceField name="fem" youngModulus="150"/>)";
    std::string xml = sceneXml("    <Node name=\"Beam\">\n"
                               "        <MeshLoader name=\"loader\" filename=\"" + boxMesh() + "\"/>\n" + fem + "\n    </Node>\n");
    expectSceneError(xml, 4, col(fem, "<TetrahedronFEMForceField"), "TetrahedronFEMForceField 'fem': needs a MechanicalObject in its node (/Beam)");
}

TEST(SoftBodyDiagnostics, TwoMassesInOneNode) {
    std::string first = R"(        <UniformMass name="mass" totalMass="0.01"/>)";
    std::string second = R"(        <MeshMatrixMass name="mass2" massDensity="1e-6"/>)";
    std::string solver = R"(        <EulerImplicitSolver name="solver"/>)";
    expectSceneError(softScene({kFem, first, second, solver}), 8, col(second, "<MeshMatrixMass"),
                     "MeshMatrixMass 'mass2': the node already has a mass; give one mass component per soft body");
}

// Two masses are an error even when the node has no solver (nothing may be silently ignored).
TEST(SoftBodyDiagnostics, TwoMassesInOneNodeWithoutSolver) {
    std::string first = R"(        <UniformMass name="mass" totalMass="0.01"/>)";
    std::string second = R"(        <MeshMatrixMass name="mass2" massDensity="1e-6"/>)";
    expectSceneError(softScene({kFem, first, second}), 8, col(second, "<MeshMatrixMass"), "MeshMatrixMass 'mass2': ");
}

TEST(SoftBodyDiagnostics, EulerImplicitSolverWithoutMass) {
    std::string solver = R"(        <EulerImplicitSolver name="solver"/>)";
    expectSceneError(softScene({kFem, solver}), 7, col(solver, "<EulerImplicitSolver"),
                     "EulerImplicitSolver 'solver': a dynamic soft body needs a mass in its node (UniformMass or MeshMatrixMass)");
}

TEST(SoftBodyDiagnostics, DampingStiffnessWithoutStiffnessDamping) {
    // dampingStiffness names the stiffness of the rayleighStiffness term: without that term it
    // would be ignored.
    const std::string mass = R"(        <UniformMass name="mass" totalMass="0.01"/>)";
    const std::string solver = R"(        <EulerImplicitSolver name="solver" dampingStiffness="positive"/>)";
    expectSceneError(softScene({kFem, mass, solver}), 8, col(solver, "dampingStiffness"),
                     "EulerImplicitSolver 'solver': attribute 'dampingStiffness': has no effect unless rayleighStiffness > 0");
}

TEST(SoftBodyDiagnostics, DampingStiffnessMisspelled) {
    const std::string mass = R"(        <UniformMass name="mass" totalMass="0.01"/>)";
    const std::string solver = R"(        <EulerImplicitSolver name="solver" rayleighStiffness="0.1" dampingStiffness="postive"/>)";
    expectSceneError(softScene({kFem, mass, solver}), 8, col(solver, "dampingStiffness"),
                     "EulerImplicitSolver 'solver': attribute 'dampingStiffness': expected one of tangent, positive, got 'postive' "
                     "(did you mean 'positive'?)");
}

TEST(SoftBodyDiagnostics, SettingAnOutputAttribute) {
    std::string loader = "        <MeshLoader name=\"loader\" filename=\"" + boxMesh() + "\" position=\"0 0 0\"/>";
    std::string xml = sceneXml("    <Node name=\"Beam\">\n" + loader + "\n    </Node>\n");
    expectSceneError(xml, 3, col(loader, "position"),
                     "MeshLoader 'loader': attribute 'position' is an output (computed by the component); it cannot be set");
}

TEST(SoftBodyDiagnostics, MeshMatrixMassDensityCountMismatch) {
    std::string mass = R"(        <MeshMatrixMass name="mass" massDensity="1e-6 2e-6"/>)";
    expectSceneError(softScene({kFem, mass}), 7, col(mass, "massDensity"),
                     "MeshMatrixMass 'mass': attribute 'massDensity': expected 1 value or one per tetrahedron (12), got 2");
}

TEST(SoftBodyDiagnostics, MeshWithoutTetrahedra) {
    // A VTK file whose cells are gone (cut after its points): the force field says which mesh has
    // no tetrahedra, not that the node lacks one.
    const auto path = freshDirectory("softbody-diagnostics-no-cells") / "points.vtk";
    writeFile(path, "# vtk DataFile Version 3.0\npoints only\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
    const std::string xml = sceneXml("<Node name=\"Body\">\n<MeshLoader name=\"loader\" filename=\"" + path.string() +
                                     "\"/>\n<MechanicalObject src=\"@loader\"/>\n<TetrahedronFEMForceField name=\"fem\" youngModulus=\"100\" poissonRatio=\"0.3\"/>\n</Node>\n");
    expectSceneErrorAt(xml, "<TetrahedronFEMForceField",
                       "TetrahedronFEMForceField 'fem': needs tetrahedra, but MeshLoader 'loader' has none (4 points, 0 triangles): a surface mesh, "
                       "or a mesh file cut short?");
}

// ---- PartialFixedConstraint ----

TEST(SoftBodyDiagnostics, PartialFixedDirectionsWrongCount) {
    std::string partial = R"(        <PartialFixedConstraint name="sym" indices="0 1" fixedDirections="1 0"/>)";
    expectSceneError(softScene({kFem, partial}), 7, col(partial, "fixedDirections"),
                     "PartialFixedConstraint 'sym': attribute 'fixedDirections': expected 3 values, got 2");
}

TEST(SoftBodyDiagnostics, PartialFixedDirectionsNotZeroOrOne) {
    std::string partial = R"(        <PartialFixedConstraint name="sym" indices="0 1" fixedDirections="1 2 0"/>)";
    expectSceneError(softScene({kFem, partial}), 7, col(partial, "fixedDirections"),
                     "PartialFixedConstraint 'sym': attribute 'fixedDirections': expected a value <= 1, got 2");
    std::string negative = R"(        <PartialFixedConstraint name="sym" indices="0 1" fixedDirections="1 -1 0"/>)";
    expectSceneError(softScene({kFem, negative}), 7, col(negative, "fixedDirections"),
                     "PartialFixedConstraint 'sym': attribute 'fixedDirections': expected indices >= 0, got -1");
}

TEST(SoftBodyDiagnostics, PartialFixedNoDirection) {
    std::string partial = R"(        <PartialFixedConstraint name="sym" indices="0 1" fixedDirections="0 0 0"/>)";
    expectSceneError(softScene({kFem, partial}), 7, col(partial, "fixedDirections"),
                     "PartialFixedConstraint 'sym': attribute 'fixedDirections': no direction is fixed (\"0 0 0\"): flag at least one axis");
}

TEST(SoftBodyDiagnostics, PartialFixedIndicesAndFixAll) {
    std::string both = R"(        <PartialFixedConstraint name="sym" indices="0 1" fixAll="true"/>)";
    expectSceneError(softScene({kFem, both}), 7, col(both, "indices"),
                     "PartialFixedConstraint 'sym': attribute 'indices': give either indices or fixAll=\"true\", not both");
    std::string neither = R"(        <PartialFixedConstraint name="sym" fixedDirections="1 0 0"/>)";
    expectSceneError(softScene({kFem, neither}), 7, col(neither, "<PartialFixedConstraint"),
                     "PartialFixedConstraint 'sym': give the nodes to hold: indices (e.g. \"@box.indices\") or fixAll=\"true\"");
}

TEST(SoftBodyDiagnostics, PartialFixedIndexOutOfRange) {
    std::string partial = R"(        <PartialFixedConstraint name="sym" indices="3 12" fixedDirections="0 1 0"/>)";
    expectSceneError(softScene({kFem, partial}), 7, col(partial, "indices"),
                     "PartialFixedConstraint 'sym': attribute 'indices': index 12 is out of range (the body has 12 nodes)");
}

// ---- Force fields in a child node (a subset of the body's tetrahedra) and BoxROI's tetrahedra ----

namespace {

// A child node "stiffLayer" of the body with `lines`, then its force field 'stiff'.
std::string childLayer(const std::vector<std::string>& lines) {
    std::string text = "        <Node name=\"stiffLayer\">\n";
    for (const auto& l : lines) text += "            " + l + "\n";
    return text + "            <TetrahedronFEMForceField name=\"stiff\" youngModulus=\"300\" poissonRatio=\"0.45\"/>\n        </Node>";
}

const std::string kStiff = "<TetrahedronFEMForceField name=\"stiff\"";
const std::string kSolver = "        <StaticSolver name=\"solver\"/>";

// A mesh file of one tetrahedron (4 nodes).
const std::string& oneTetMesh() {
    static const std::string path = [] {
        auto p = freshDirectory("softbody-diagnostics-one-tet") / "tet.vtk";
        writeFile(p, "# vtk DataFile Version 3.0\ntet\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
                     "0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
        return p.string();
    }();
    return path;
}

}  // namespace

TEST(SoftBodyDiagnostics, SubsetFieldMeshWithAnotherNodeCount) {
    const std::string xml = softScene({kFem, childLayer({"<MeshLoader name=\"other\" filename=\"" + oneTetMesh() + "\"/>"})});
    expectSceneErrorAt(xml, kStiff,
                       "TetrahedronFEMForceField 'stiff': the mesh has 4 nodes but MechanicalObject 'dofs' has 12 (in /Beam): a force field in "
                       "a child node numbers the tetrahedra with the body's nodes, so its mesh holds all of them (e.g. "
                       "position=\"@../loader.position\")");
}

TEST(SoftBodyDiagnostics, SubsetFieldMeshElsewhere) {
    const std::string xml =
        softScene({kFem, childLayer({"<MeshLoader name=\"moved\" filename=\"" + boxMesh() + "\" translation=\"1 0 0\"/>"})});
    expectSceneErrorAt(xml, kStiff,
                       "TetrahedronFEMForceField 'stiff': node 0 of its node's mesh is at (1 0 0) but node 0 of MechanicalObject 'dofs' is at "
                       "(0 0 0) at rest: a force field in a child node uses the body's nodes (e.g. position=\"@../loader.position\")");
}

TEST(SoftBodyDiagnostics, SubsetTetrahedronNotInTheBody) {
    // Nodes 0 2 3 6 span two cells of the 2 x 1 x 1 box: a positive tetrahedron, but not one of the mesh's.
    const std::string xml = softScene(
        {kFem, kSolver, childLayer({"<MeshTopology name=\"container\" position=\"@../loader.position\" tetrahedra=\"0 2 3 6\"/>"})});
    expectSceneErrorAt(xml, kStiff,
                       "TetrahedronFEMForceField 'stiff': tetrahedron 0 of its node's mesh (nodes 0 2 3 6) is not a tetrahedron of "
                       "MechanicalObject 'dofs' (those of TetrahedronFEMForceField 'fem' in /Beam): a force field in a child node acts on "
                       "some of the body's tetrahedra, e.g. tetrahedra=\"@../box.tetrahedraInROI\" from a BoxROI of the body's node");
}

TEST(SoftBodyDiagnostics, SubsetFromAnEmptyBoxSelection) {
    const std::string box = R"(        <BoxROI name="layer" box="10 10 10 11 11 11" strict="false"/>)";
    const std::string xml = softScene({kFem, box, kSolver,
                                       childLayer({"<MeshTopology name=\"container\" position=\"@../loader.position\" "
                                                   "tetrahedra=\"@../layer.tetrahedraInROI\"/>"})});
    expectSceneErrorAt(xml, kStiff,
                       "TetrahedronFEMForceField 'stiff': needs tetrahedra, but MeshTopology 'container' has none: its "
                       "tetrahedra=\"@../layer.tetrahedraInROI\" is empty: BoxROI 'layer' selects none of the 12 tetrahedra of MeshTopology "
                       "'topology' (strict=\"false\": the centroid inside a box; check box=\"10 10 10 11 11 11\")");
}

namespace {
// A body on a point list (one tetrahedron's corners), no mesh in its node, and `lines`.
std::string pointsScene(const std::vector<std::string>& lines) {
    std::string body = "    <Node name=\"Points\">\n"
                       "        <MechanicalObject name=\"dofs\" position=\"0 0 0  1 0 0  0 1 0  0 0 1\"/>\n";
    for (const auto& l : lines) body += l + "\n";
    return sceneXml(body + "    </Node>\n");
}
}  // namespace

TEST(SoftBodyDiagnostics, TetrahedraInRoiOfANodeWithoutTetrahedra) {
    const std::string xml = pointsScene({R"(        <BoxROI name="box" box="-1 -1 -1 2 2 2"/>)",
                                         childLayer({"<MeshTopology name=\"container\" position=\"@../dofs.rest_position\" "
                                                     "tetrahedra=\"@../box.tetrahedraInROI\"/>"})});
    expectSceneErrorAt(xml, kStiff,
                       "TetrahedronFEMForceField 'stiff': needs tetrahedra, but MeshTopology 'container' has none: its "
                       "tetrahedra=\"@../box.tetrahedraInROI\" is empty: BoxROI 'box' has no tetrahedra to select from: its node (/Points) "
                       "has no tetrahedral mesh (add the body's MeshTopology there)");
}

TEST(SoftBodyDiagnostics, BoxRoiStrictWithoutTetrahedra) {
    const std::string box = R"(        <BoxROI name="box" box="-1 -1 -1 2 2 2" strict="false"/>)";
    expectSceneErrorAt(pointsScene({box}), "strict=",
                       "BoxROI 'box': attribute 'strict': applies to the tetrahedra of the node's mesh, but the node (/Points) has no mesh: "
                       "remove strict, or add the tetrahedral MeshTopology to the node");
}

TEST(SoftBodyDiagnostics, SubsetFieldOfABodyWithoutTetrahedra) {
    const std::string xml = pointsScene(
        {kSolver, childLayer({"<MeshTopology name=\"container\" position=\"@../dofs.rest_position\" tetrahedra=\"0 1 2 3\"/>"})});
    expectSceneErrorAt(xml, kStiff,
                       "TetrahedronFEMForceField 'stiff': acts on MechanicalObject 'dofs' of /Points, which has no tetrahedra: a force field "
                       "in a child node takes a subset of the body's, so the body's node needs its tetrahedral mesh (a MeshTopology) or a "
                       "force field on all of them");
}
