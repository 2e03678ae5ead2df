#include "solver/MultibodyIntegrator.h"

#include "core/Scene.h"

namespace soro {

void MultibodyIntegrator::init(Scene&) {
    if (getNode()->getParent()) fail("belongs in the root node (it integrates the whole multibody system)");
}

}  // namespace soro
