#include "solver/registerComponents.h"

#include "solver/EulerImplicitSolver.h"
#include "solver/MultibodyIntegrator.h"
#include "solver/SparseLDLSolver.h"
#include "solver/StaticSolver.h"

namespace soro {

void registerSolverComponents(Registry& r) {
    r.setModule("solver");
    r.add<StaticSolver>("StaticSolver", "Quasi-static soft body: Newton with line search at every sample");
    r.add<EulerImplicitSolver>("EulerImplicitSolver", "Dynamic soft body: backward Euler with Rayleigh damping");
    r.add<SparseLDLSolver>("SparseLDLSolver", "CHOLMOD Cholesky settings for the node's soft body (supernodal or simplicial, by the factor's density)");
    r.add<MultibodyIntegrator>("MultibodyIntegrator", "Simbody integrator settings for the rigid bodies (method, accuracy)");
}

}  // namespace soro
