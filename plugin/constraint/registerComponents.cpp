#include "constraint/registerComponents.h"

#include "constraint/BarycentricMapping.h"
#include "constraint/CableConstraint.h"
#include "constraint/ConstraintMonitor.h"
#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "constraint/SurfacePressureConstraint.h"

namespace soro {

void registerConstraintComponents(Registry& r) {
    r.setModule("constraint");
    r.add<BarycentricMapping>("BarycentricMapping", "Embeds the points of its node in the tetrahedra of the parent soft body");
    r.add<CableConstraint>("CableConstraint", "A cable shortened by a displacement or pulled by a force (direct actuation)");
    r.add<CableActuator>("CableActuator", "A cable driven by a controller, with the same limits");
    r.add<SurfacePressureConstraint>("SurfacePressureConstraint",
                                     "A closed cavity under an imposed pressure or volume growth (lambda: pressure, kPa; delta: volume growth, mm3)");
    r.add<PositionEffector>("PositionEffector", "Observed points with goals (delta_e, Eq. 4)");
    r.add<ConstraintSolver>("ConstraintSolver", "Free motion, W_aa and W_ea, the actuation solve and the correction at every sample");
    r.add<JacobianAnalysis>("JacobianAnalysis", "The Jacobian J = W_ea W_aa^+ (Eq. 12), its singular values and rank at every sample; warns when near-singular");
    r.add<ConstraintMonitor>("ConstraintMonitor", "Writes W_ea, W_aa, J, tensions, shortenings and effector positions as JSON Lines");
}

}  // namespace soro
