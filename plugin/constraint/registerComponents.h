#pragma once
#include "core/Registry.h"

namespace soro {
// The constraint module: mappings, cables, effectors and the constraint solver (Eq. 4-14).
void registerConstraintComponents(Registry& registry);
}
