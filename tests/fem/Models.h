#pragma once
// The force fields under test, built on one mesh (tests only).
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/HyperelasticTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"

#include <memory>
#include <string>

namespace soro::fem::test {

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
