#pragma once
// The sparse direct solver of the node's soft body: CHOLMOD's Cholesky (LL^T), supernodal with
// OpenBLAS where the factor is dense enough and simplicial otherwise (fem/CholmodSolver.h,
// docs/solvers.md), the symbolic analysis kept while the pattern does not change, a numeric
// refactorization per assembly, several right-hand sides per solve. Optional: a solver without one
// uses the same with default settings. (SOFA's name; the factorization is LL^T, K being SPD.)
#include "core/Component.h"

namespace soro {

class SparseLDLSolver : public Component {
public:
    Attr<int> blasThreads{this, "blasThreads", 1, "", "OpenBLAS threads (process-wide; 1 is fastest for small meshes)",
                          Check().atLeast(1)};
};

}  // namespace soro
