#pragma once
// The force fields under test, built on one mesh (tests only).
#include "fem/BoxMesh.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/HyperelasticTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"

#include <memory>
#include <string>

namespace soro::fem::test {

// A 2x1x1-cell box (12 tets) with per-element constants, so that element indexing is exercised.
struct GradedBox {
    TetMesh mesh = makeBoxMesh(Vec3(2, 1, 1.5), 2, 1, 1);
    TetElements elements{mesh.points, mesh.tetrahedra};
    std::vector<Lame> lame;
    Eigen::VectorXd X = elements.getRestVector();  // rest positions, 3n
    GradedBox() {
        std::vector<double> E, nu;
        for (std::size_t e = 0; e < mesh.tetrahedra.size(); ++e) {
            E.push_back(800 + 50.0 * e);
            nu.push_back(0.2 + 0.02 * e);
        }
        lame = lameFromYoungPoisson(E, nu, mesh.tetrahedra.size());
    }
};

struct NamedModel {
    std::string name;
    std::shared_ptr<TetForceField> ff;
};

// The five models with the same per-element constants. The corotational ones are the Energy
// formulation (exact gradient and Hessian: what the derivative checks test); the Sofa formulation
// has its own tests (test_corotational_sofa.cpp).
inline std::vector<NamedModel> makeAllModels(const TetElements& el, const std::vector<Lame>& lame) {
    using Co = CorotationalTetrahedronFEM;
    using Hy = HyperelasticTetrahedronFEM;
    return {
        {"Linear", std::make_shared<LinearTetrahedronFEM>(el, lame)},
        {"CorotationalLarge", std::make_shared<Co>(el, lame, Co::Method::Large, Co::Formulation::Energy)},
        {"CorotationalPolar", std::make_shared<Co>(el, lame, Co::Method::Polar, Co::Formulation::Energy)},
        {"NeoHookean", std::make_shared<Hy>(el, lame, Hy::Material::NeoHookean)},
        {"StVenantKirchhoff", std::make_shared<Hy>(el, lame, Hy::Material::StVenantKirchhoff)},
    };
}

}  // namespace soro::fem::test
