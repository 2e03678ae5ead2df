#pragma once
#include "core/Registry.h"

namespace soro {
// The solver module: integrator settings and (later) the soft-body solvers.
void registerSolverComponents(Registry& registry);
}
