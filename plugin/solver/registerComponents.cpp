#include "solver/registerComponents.h"

#include "solver/MultibodyIntegrator.h"

namespace soro {

void registerSolverComponents(Registry& r) {
    r.setModule("solver");
    r.add<MultibodyIntegrator>("MultibodyIntegrator", "Simbody integrator settings for the rigid bodies (method, accuracy)");
}

}  // namespace soro
