// VTKExporter: the .vtu files read back with soro's own mesh reader and with pugixml, the .pvd
// collection after every sample, and the scene errors.
#include "IoTestUtil.h"

#include "fem/TetForceField.h"
#include "mesh/MeshReader.h"
#include "softbody/BoundaryConditions.h"
#include "softbody/SoftBodyParts.h"

#include <pugixml.hpp>

#include <sstream>

using namespace soro;
using namespace soro::test;

namespace {

// The values of the DataArray named `name` of a .vtu file (ascii).
std::vector<double> readDataArray(const std::filesystem::path& vtu, const std::string& name) {
    pugi::xml_document doc;
    EXPECT_TRUE(doc.load_file(vtu.string().c_str())) << vtu;
    pugi::xml_node array = doc.select_node(("//DataArray[@Name='" + name + "']").c_str()).node();
    EXPECT_TRUE(array) << name << " in " << vtu;
    std::istringstream in(array.text().get());
    std::vector<double> values;
    for (double v; in >> v;) values.push_back(v);
    return values;
}

struct DataSet {
    double timestep;
    std::string file;
};

// The DataSets of a .pvd; fails the test when it does not parse as a VTK collection.
std::vector<DataSet> readCollection(const std::filesystem::path& pvd) {
    pugi::xml_document doc;
    pugi::xml_parse_result parsed = doc.load_file(pvd.string().c_str());
    EXPECT_TRUE(parsed) << pvd << ": " << parsed.description();
    pugi::xml_node root = doc.child("VTKFile");
    EXPECT_STREQ(root.attribute("type").as_string(), "Collection");
    std::vector<DataSet> out;
    for (pugi::xml_node d : root.child("Collection").children("DataSet"))
        out.push_back({d.attribute("timestep").as_double(), d.attribute("file").as_string()});
    return out;
}

std::string vtuName(const std::string& stem, long sample) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06ld.vtu", stem.c_str(), sample);
    return name;
}

const fem::TetForceField& beamForceField(Scene& scene) {
    return dynamic_cast<SoftForceField&>(*scene.findComponent("Beam/ff")).getForceField();
}

}  // namespace

TEST(VTKExporter, FilesMatchTheStateAtEachExportedSample) {
    auto dir = freshDirectory("vtk-state");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <VTKExporter filename="vtk/beam" every="2" fields="displacement vonMises"/>)");
    auto scene = Scene::loadText(xml, "beam.xml");
    Simulation simulation(*scene);
    runScene(simulation, 7, dir / "out");
    const std::vector<Eigen::VectorXd> x = recordPositions(xml, 7, dir / "record");
    const MechanicalObject& body = beamBody(*scene);
    const fem::TetMesh box = fem::makeBoxMesh(fem::Vec3(40, 10, 10), 4, 1, 1);
    const int n = body.getNodeCount();
    ASSERT_EQ(n, static_cast<int>(box.points.size()));

    // Exported: samples 0, 2, 4, 6 (every 2), nothing else, no temporary file left.
    const auto out = dir / "out" / "vtk";
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(out)) files.push_back(entry.path().filename().string());
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files, (std::vector<std::string>{"beam.pvd", vtuName("beam", 0), vtuName("beam", 2), vtuName("beam", 4), vtuName("beam", 6)}));

    for (long k : {0L, 2L, 4L, 6L}) {
        SCOPED_TRACE("sample " + std::to_string(k));
        const auto vtu = out / vtuName("beam", k);
        // soro's reader: node count, tetrahedra, positions x_k exactly (17 digits read back).
        mesh::VolumeMesh read = mesh::readMesh(vtu.string());
        EXPECT_EQ(read.format, "vtu-ascii");
        ASSERT_EQ(static_cast<int>(read.points.size()), n);
        EXPECT_EQ(read.tetrahedra, box.tetrahedra);
        for (int i = 0; i < n; ++i) EXPECT_TRUE(read.points[i] == x[k].segment<3>(3 * i)) << "node " << i;

        // displacement = x - rest.
        std::vector<double> u = readDataArray(vtu, "displacement");
        ASSERT_EQ(static_cast<int>(u.size()), 3 * n);
        for (int d = 0; d < 3 * n; ++d) EXPECT_EQ(u[d], x[k][d] - body.getRestPositions()[d]);

        // vonMises: calcVonMisesStress of the force field, zero at rest, positive under load.
        std::vector<double> s = readDataArray(vtu, "vonMises");
        EXPECT_EQ(s, beamForceField(*scene).calcVonMisesStress(x[k]));
        ASSERT_EQ(s.size(), box.tetrahedra.size());
        const double maxStress = *std::max_element(s.begin(), s.end());
        if (k == 0) EXPECT_LT(maxStress, 1e-9);
        else EXPECT_GT(maxStress, 1e-3);
        EXPECT_GE(*std::min_element(s.begin(), s.end()), 0.0);
    }
    // The beam moved between exported samples.
    EXPECT_GT((x[6] - x[2]).norm(), 1e-6);

    // The collection: every file with its time.
    std::vector<DataSet> sets = readCollection(out / "beam.pvd");
    ASSERT_EQ(sets.size(), 4u);
    for (size_t i = 0; i < sets.size(); ++i) {
        EXPECT_EQ(sets[i].file, vtuName("beam", 2 * i));
        EXPECT_NEAR(sets[i].timestep, 0.02 * i, 1e-12);
    }
}

TEST(VTKExporter, CollectionIsCompleteAfterEverySample) {
    // A run may stop after any sample: the .pvd must then parse and list every file written.
    auto dir = freshDirectory("vtk-pvd");
    auto scene = Scene::loadText(beamScene(writeBeamMesh(dir), R"(        <VTKExporter fields="velocity"/>)"), "beam.xml");
    Simulation simulation(*scene);
    int checked = 0;
    runScene(simulation, 4, dir, [&](const SampleInfo& sample, long) {
        // Default base name: the node's name.
        std::vector<DataSet> sets = readCollection(dir / "Beam.pvd");
        ASSERT_EQ(static_cast<long>(sets.size()), sample.index + 1);
        EXPECT_EQ(sets.back().file, vtuName("Beam", sample.index));
        EXPECT_DOUBLE_EQ(sets.back().timestep, sample.time);
        EXPECT_TRUE(std::filesystem::exists(dir / sets.back().file));
        EXPECT_FALSE(std::filesystem::exists(dir / "Beam.pvd.tmp"));
        ++checked;
    });
    EXPECT_EQ(checked, 5);
    // Only the requested field.
    const auto last = dir / vtuName("Beam", 4);
    EXPECT_EQ(readDataArray(last, "velocity").size(), 3u * beamBody(*scene).getNodeCount());
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file(last.string().c_str()));
    EXPECT_FALSE(doc.select_node("//DataArray[@Name='displacement']"));
    EXPECT_FALSE(doc.select_node("//DataArray[@Name='vonMises']"));
}

TEST(VTKExporter, UnknownFieldIsAnErrorAtTheAttribute) {
    auto dir = freshDirectory("vtk-errors");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <VTKExporter name="vtk" fields="displacement vonMisses"/>)");
    auto [line, column] = lineColumn(xml, "fields=");
    expectSceneError(xml, line, column,
                     "VTKExporter 'vtk': attribute 'fields': unknown field 'vonMisses' (did you mean 'vonMises'?)");
}

TEST(VTKExporter, NeedsAMechanicalObjectInItsNode) {
    const std::string xml = sceneXml("    <Node name=\"Empty\">\n        <VTKExporter name=\"vtk\"/>\n    </Node>\n");
    auto [line, column] = lineColumn(xml, "<VTKExporter");
    expectSceneError(xml, line, column, "VTKExporter 'vtk': needs a MechanicalObject in its node (/Empty)");
}

TEST(VTKExporter, VonMisesNeedsAForceField) {
    auto dir = freshDirectory("vtk-no-ff");
    const std::string xml = sceneXml("    <Node name=\"Body\">\n        <MeshLoader name=\"loader\" filename=\"" +
                                     writeBeamMesh(dir).string() +
                                     "\"/>\n        <MechanicalObject src=\"@loader\"/>\n        <VTKExporter name=\"vtk\" fields=\"vonMises\"/>\n    </Node>\n");
    auto [line, column] = lineColumn(xml, "fields=");
    expectSceneError(xml, line, column, "VTKExporter 'vtk': attribute 'fields': vonMises needs a force field in /Body");
}

TEST(VTKExporter, VonMisesAddsTheFieldsOfChildNodesOnTheirCells) {
    // A stiffer layer (E = 300, the body's 150, same Poisson ratio) on the tetrahedra whose centroid
    // has x < 20, in a child node: each cell's value is the body field's plus, on the layer's cells,
    // the layer's. Same strain and Poisson ratio: the layer's stress is twice the body's there.
    auto dir = freshDirectory("vtk-subset");
    const std::string xml = beamScene(writeBeamMesh(dir), R"(        <BoxROI name="layerBox" box="-1 -1 -1 20 11 11" strict="false"/>
        <Node name="layer">
            <MeshTopology name="container" position="@../loader.position" tetrahedra="@../layerBox.tetrahedraInROI"/>
            <TetrahedronFEMForceField name="stiff" method="large" youngModulus="300" poissonRatio="0.45"/>
        </Node>
        <VTKExporter filename="vtk/beam" fields="vonMises"/>)");
    auto scene = Scene::loadText(xml, "layer.xml");
    Simulation simulation(*scene);
    runScene(simulation, 3, dir / "out");
    const Eigen::VectorXd& x = beamBody(*scene).getState(simulation.getState()).x;
    const std::vector<double> body = beamForceField(*scene).calcVonMisesStress(x);
    const std::vector<double> layer =
        dynamic_cast<SoftForceField&>(*scene->findComponent("Beam/layer/stiff")).getForceField().calcVonMisesStress(x);
    const std::vector<int>& cells = dynamic_cast<BoxROI&>(*scene->findComponent("Beam/layerBox")).tetrahedronIndices.get();
    ASSERT_EQ(layer.size(), cells.size());
    ASSERT_EQ(cells.size(), 12u);  // 2 of the 4 cells
    std::vector<double> expected = body;
    for (size_t i = 0; i < cells.size(); ++i) {
        expected[static_cast<size_t>(cells[i])] += layer[i];
        EXPECT_NEAR(layer[i], 2 * body[static_cast<size_t>(cells[i])], 1e-9 * layer[i]) << "cell " << cells[i];
    }
    const std::vector<double> written = readDataArray(dir / "out" / "vtk" / vtuName("beam", 3), "vonMises");
    ASSERT_EQ(written.size(), expected.size());
    for (size_t e = 0; e < expected.size(); ++e) EXPECT_DOUBLE_EQ(written[e], expected[e]) << "cell " << e;
    EXPECT_GT(*std::max_element(expected.begin(), expected.end()), 1e-3);
}
