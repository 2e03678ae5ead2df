#include "io/registerComponents.h"

#include "io/WriteState.h"

namespace soro {

void registerIoComponents(Registry& r) {
    r.setModule("io");
    r.add<WriteState>("WriteState", "Writes the state of its node's components as CSV at every (or every N-th) sample");
}

}  // namespace soro
