#include "constraint/ConstraintPoints.h"

#include "constraint/BarycentricMapping.h"
#include "constraint/ConstraintSolver.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"

#include <numeric>

namespace soro {

ConstraintPoints ConstraintPoints::find(const Component& user, Scene& scene) {
    ConstraintPoints set;
    for (const auto& c : user.getNode()->getComponents())
        if (auto* mapping = dynamic_cast<BarycentricMapping*>(c.get())) {
            if (set.mapping_) user.fail("the node holds several BarycentricMappings");
            scene.requireInitialized(*mapping);
            set.mapping_ = mapping;
        }
    if (set.mapping_) {
        set.body_ = &set.mapping_->getInput();
        set.points_ = &set.mapping_->getOutput();
    } else {
        set.body_ = set.points_ = &findNodeMechanicalObject(user, scene);
    }
    return set;
}

int ConstraintPoints::size() const { return static_cast<int>(points_->rest_position.get().size()); }

const std::vector<Vec3>& ConstraintPoints::getRestPositions() const { return points_->rest_position.get(); }

void ConstraintPoints::calcPositions(const Eigen::VectorXd& x, std::vector<Vec3>& out) const {
    if (mapping_) {
        mapping_->getEmbedding().mapPositions(x, out);
        return;
    }
    out.resize(x.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = x.segment<3>(3 * i);
}

void ConstraintPoints::addRowsToBody(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnPoints,
                                     Eigen::Ref<Eigen::MatrixXd> rowsOnBody) const {
    if (mapping_) mapping_->getEmbedding().addTransposedRows(rowsOnPoints, rowsOnBody);
    else rowsOnBody += rowsOnPoints;
}

std::vector<int> selectPoints(const Component& user, const Attr<std::vector<int>>& indices, const ConstraintPoints& points) {
    const int n = points.size();
    if (indices.get().empty()) {
        std::vector<int> all(n);
        std::iota(all.begin(), all.end(), 0);
        return all;
    }
    for (int i : indices.get())
        if (i >= n)
            user.fail(indices, "index " + std::to_string(i) + " is out of range (" + points.getPointsObject().describe() + " has " +
                                   std::to_string(n) + (n == 1 ? " point)" : " points)"));
    return indices.get();
}

void requireOneConstraintSolver(const Component& user) {
    // The ConstraintSolvers of the user's node and its ancestors (each collects its node and below).
    std::vector<const ConstraintSolver*> solvers;
    for (const Node* node = user.getNode(); node; node = node->getParent())
        for (const auto& c : node->getComponents())
            if (auto* solver = dynamic_cast<const ConstraintSolver*>(c.get())) solvers.push_back(solver);
    if (solvers.empty())
        user.fail("no ConstraintSolver in its node or above (" + user.getNode()->getPath() +
                  "): nothing would act on it; add one next to the soft body's StaticSolver or EulerImplicitSolver");
    if (solvers.size() > 1) {
        std::string list;
        for (const ConstraintSolver* s : solvers) list += (list.empty() ? "" : ", ") + s->describe() + " in " + s->getNode()->getPath();
        user.fail("is under several ConstraintSolvers (" + list + "); keep one per soft body");
    }
}

}  // namespace soro
