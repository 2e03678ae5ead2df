// Every module of the soro library, in layer order: one line per module.
#include "constraint/registerComponents.h"
#include "control/registerComponents.h"
#include "core/registerComponents.h"
#include "io/registerComponents.h"
#include "multibody/registerComponents.h"
#include "softbody/registerComponents.h"
#include "solver/registerComponents.h"

namespace soro {

void registerBuiltinComponents(Registry& registry) {
    registerCoreComponents(registry);
    registerMultibodyComponents(registry);
    registerSoftBodyComponents(registry);
    registerSolverComponents(registry);
    registerConstraintComponents(registry);
    registerControlComponents(registry);
    registerIoComponents(registry);
    registry.setModule("scene");
}

}  // namespace soro
