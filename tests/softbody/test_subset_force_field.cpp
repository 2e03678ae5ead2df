// A force field in a child node without a MechanicalObject, on some of the body's tetrahedra (the
// stiffer layer of SoftRobots' PneunetGripper), added to the body's own: exact additivity against
// one field with the summed modulus, a half-stiffened beam between the two homogeneous ones, and
// the model's energy, forces and stiffness against the two fields built independently here.
#include "../core/SceneTestUtil.h"

#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"
#include "io/GridMesh.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"
#include "solver/SoftBodySolver.h"

#include <Eigen/Dense>

using namespace soro;
using namespace soro::test;

namespace {

// A 100 x 10 x 10 mm cantilever (10 x 2 x 2 cells, 240 tetrahedra) clamped at x = 0, loaded at the
// tip by `tipLoad` mN in -z, with `field` in its node and `child` (a BoxROI and a child node) after.
std::string beamScene(const std::string& field, const std::string& child, double tipLoad = 1.0) {
    return R"(<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <GridMesh name="grid" max="100 10 10" n="10 2 2"/>
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        )" + field + R"(
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <BoxROI name="tip" box="99.999 -1 -1 101 11 11"/>
        <ConstantForceField indices="@tip.indices" totalForce="0 0 -)" + formatValue(tipLoad) + R"("/>
        <StaticSolver name="solver"/>
)" + child + R"(    </Node>
</Node>)";
}

// A child node whose force field (`field`, on the tetrahedra whose centroid is in `box`) adds to the body's.
std::string layer(const std::string& box, const std::string& field) {
    return R"(        <BoxROI name="layerBox" box=")" + box + R"(" strict="false"/>
        <Node name="layer">
            <MeshTopology name="container" position="@../grid.position" tetrahedra="@../layerBox.tetrahedraInROI"/>
            )" + field + R"(
        </Node>
)";
}

std::string femField(const std::string& method, double E, const std::string& name = "fem") {
    return "<TetrahedronFEMForceField name=\"" + name + "\" method=\"" + method + "\" youngModulus=\"" + formatValue(E) +
           "\" poissonRatio=\"0.3\"/>";
}

const char* kAllTetrahedra = "-1 -1 -1 101 11 11";
const char* kFirstHalf = "-1 -1 -1 50 11 11";  // centroids at x < 50: cells 0-4

struct Solved {
    std::unique_ptr<Scene> scene;
    Eigen::VectorXd x;
    const MechanicalObject* body = nullptr;
    Eigen::VectorXd u() const { return x - body->getRestPositions(); }
};

Solved solve(const std::string& xml) {
    Solved s{Scene::loadText(xml, "subset.xml"), {}, nullptr};
    s.body = dynamic_cast<const MechanicalObject*>(s.scene->findComponent("Beam/dofs"));
    Simulation simulation(*s.scene);
    RunOptions options;
    options.samples = 1;
    options.outputDirectory = freshDirectory("subset-run").string();
    simulation.run(options);
    s.x = s.body->getState(simulation.getState()).x;
    return s;
}

double tipDeflection(const Solved& s) {
    const Eigen::VectorXd u = s.u();
    double sum = 0;
    int count = 0;
    const auto& rest = s.body->rest_position.get();
    for (size_t i = 0; i < rest.size(); ++i)
        if (rest[i].x() > 99.999) sum += u[3 * static_cast<Eigen::Index>(i) + 2], ++count;
    return -sum / count;
}

// Dense K from element blocks.
struct DenseSink : fem::ElementMatrixSink {
    Eigen::MatrixXd K;
    explicit DenseSink(int dofs) : K(Eigen::MatrixXd::Zero(dofs, dofs)) {}
    void addElementMatrix(const fem::Tet& t, const fem::Mat12& Ke) override {
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) K.block<3, 3>(3 * t[a], 3 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
    }
};

}  // namespace

TEST(SubsetForceField, OnAllTetrahedraAddsExactly) {
    // E = 500 on the body plus E = 1000 in a child node on all its tetrahedra = one field of E = 1500:
    // to round-off for the linear field (one Newton step), and to the Newton tolerance (1e-10 of the
    // load) for SOFA's corotational "large" (its rotation does not depend on E: the same iterates).
    for (const std::string method : {"small", "large"}) {
        SCOPED_TRACE(method);
        const double load = method == "small" ? 1.0 : 100.0;  // large: a 9 mm tip deflection
        const Solved one = solve(beamScene(femField(method, 1500), "", load));
        const Solved two = solve(beamScene(femField(method, 500), layer(kAllTetrahedra, femField(method, 1000, "stiff")), load));
        const double scale = one.u().cwiseAbs().maxCoeff();
        EXPECT_GT(scale, method == "small" ? 0.05 : 5.0);
        EXPECT_LT((two.u() - one.u()).cwiseAbs().maxCoeff(), (method == "small" ? 1e-12 : 1e-8) * scale);
    }
}

TEST(SubsetForceField, HyperelasticInAChildNodeAddsExactly) {
    // NeoHookean constants are linear in E at a fixed Poisson ratio: 500 + 1000 = 1500.
    auto neo = [](double E, const char* name) {
        return "<TetrahedronHyperelasticFEMForceField name=\"" + std::string(name) + "\" youngModulus=\"" + formatValue(E) +
               "\" poissonRatio=\"0.3\"/>";
    };
    const Solved one = solve(beamScene(neo(1500, "neo"), "", 100.0));
    const Solved two = solve(beamScene(neo(500, "neo"), layer(kAllTetrahedra, neo(1000, "stiff")), 100.0));
    const double scale = one.u().cwiseAbs().maxCoeff();
    EXPECT_GT(scale, 5.0);
    EXPECT_LT((two.u() - one.u()).cwiseAbs().maxCoeff(), 1e-8 * scale);
}

TEST(SubsetForceField, HalfTheBeamStiffenedSitsBetweenTheHomogeneousOnes) {
    const double soft = tipDeflection(solve(beamScene(femField("small", 500), "")));
    const double stiff = tipDeflection(solve(beamScene(femField("small", 1500), "")));
    const Solved half = solve(beamScene(femField("small", 500), layer(kFirstHalf, femField("small", 1000, "stiff"))));
    const double mixed = tipDeflection(half);
    EXPECT_GT(stiff, 0.0);
    EXPECT_GT(mixed, stiff * 1.05);
    EXPECT_LT(mixed, soft * 0.95);
    // The clamped half carries most of the bending moment: stiffening it matters more than the tip half.
    const double tipHalf = tipDeflection(solve(beamScene(femField("small", 500), layer("50 -1 -1 101 11 11", femField("small", 1000, "stiff")))));
    EXPECT_LT(mixed, tipHalf);
}

TEST(SubsetForceField, ModelIsTheSumOfTheFieldsBuiltIndependently) {
    // The solver's model against LinearTetrahedronFEM on all tetrahedra (E = 500) plus one on those
    // whose centroid has x < 50 (E = 1000), picked here from the grid: energy, force and stiffness
    // at the solved (deformed) state, with the corotational "large" layer as well.
    for (const std::string method : {"small", "large"}) {
        SCOPED_TRACE(method);
        const Solved half = solve(beamScene(femField("small", 500), layer(kFirstHalf, femField(method, 1000, "stiff")), 5.0));
        const auto& grid = dynamic_cast<const GridMesh&>(*half.scene->findComponent("Beam/grid"));
        const std::vector<Vec3>& p = grid.getPositions();
        std::vector<fem::Tet> firstHalf;
        for (const fem::Tet& t : grid.getTetrahedra())
            if ((p[t[0]] + p[t[1]] + p[t[2]] + p[t[3]]).x() / 4 < 50) firstHalf.push_back(t);
        ASSERT_EQ(firstHalf.size(), 120u);
        const fem::LinearTetrahedronFEM body(p, grid.getTetrahedra(), 500.0, 0.3);
        std::unique_ptr<fem::TetForceField> layerField;
        const fem::TetElements layerElements(p, firstHalf);
        const auto lame = fem::lameFromYoungPoisson(1000.0, 0.3, static_cast<int>(firstHalf.size()));
        if (method == "small") layerField = std::make_unique<fem::LinearTetrahedronFEM>(layerElements, lame);
        else
            layerField = std::make_unique<fem::CorotationalTetrahedronFEM>(layerElements, lame, fem::CorotationalTetrahedronFEM::Method::Large,
                                                                           fem::CorotationalTetrahedronFEM::Formulation::Sofa);

        const fem::SoftBodyModel& model = dynamic_cast<const SoftBodySolver&>(*half.scene->findComponent("Beam/solver")).getModel();
        ASSERT_EQ(model.forceFields.size(), 2u);
        EXPECT_EQ(model.tetrahedra, grid.getTetrahedra());
        const Eigen::VectorXd& x = half.x;
        const int dofs = static_cast<int>(x.size());
        // Energy (the linear layer's: the large one has no potential, its energy is still defined).
        const double W = body.calcEnergy(x) + layerField->calcEnergy(x);
        EXPECT_NEAR(model.calcStrainEnergy(x), W, 1e-12 * W);
        // Force.
        Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs), fModel;
        body.addForce(x, f);
        layerField->addForce(x, f);
        model.calcInternalForce(x, fModel);
        EXPECT_LT((fModel - f).cwiseAbs().maxCoeff(), 1e-12 * f.cwiseAbs().maxCoeff());
        // Stiffness, assembled into the body's pattern, on the free DOFs.
        DenseSink dense(dofs);
        body.addStiffness(x, dense);
        layerField->addStiffness(x, dense);
        fem::SparseAssembler K = model.makeAssembler();
        model.assembleStiffness(x, 1.0, K);
        EXPECT_EQ(K.getSearchedElementCount(), 0);  // the layer's elements found by their nodes
        Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(dofs, -1.0, 1.0);
        model.zeroFixed(v);
        const Eigen::VectorXd Kv = K.getUpperView().selfadjointView<Eigen::Upper>() * v;
        Eigen::VectorXd expected = dense.K * v;
        model.zeroFixed(expected);
        Eigen::VectorXd got = Kv;
        model.zeroFixed(got);
        EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
    }
}
