#pragma once
#include "core/Registry.h"

namespace soro {
// The control module: controllers (Sec. III of the seed paper) and their goals.
void registerControlComponents(Registry& registry);
}
