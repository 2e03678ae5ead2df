#include "core/registerComponents.h"

#include "core/RequiredPlugin.h"
#include "core/Value.h"

namespace soro {

void registerCoreComponents(Registry& r) {
    r.setModule("core");
    r.add<RequiredPlugin>("RequiredPlugin", "Loads a plugin library that adds components (before the scene is built)");
    r.add<Value>("Value", "One named number that other attributes take by data link (@name.value), e.g. a quantity shared by included parts");
}

}  // namespace soro
