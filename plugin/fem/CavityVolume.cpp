#include "fem/CavityVolume.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <utility>

namespace soro::fem {

namespace {

Eigen::Vector3d node(const Eigen::VectorXd& x, int i) { return x.segment<3>(3 * i); }

// [v]_x: the matrix of u -> v x u.
Eigen::Matrix3d cross(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

}  // namespace

double calcCavityVolume(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x) {
    double sixV = 0;
    for (const Triangle& t : triangles) sixV += node(x, t[0]).dot(node(x, t[1]).cross(node(x, t[2])));
    return sixV / 6.0;
}

Eigen::VectorXd calcCavityVolumeGradient(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
    for (const Triangle& t : triangles)
        for (int k = 0; k < 3; ++k) {
            const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
            g.segment<3>(3 * a) += node(x, b).cross(node(x, c)) / 6.0;
        }
    return g;
}

void forEachCavityVolumeHessianBlock(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x,
                                     const std::function<void(int, int, const Eigen::Matrix3d&)>& add) {
    for (const Triangle& t : triangles)
        for (int k = 0; k < 3; ++k) {
            const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
            // d(x_b x x_c)/dx_b = -[x_c]_x, d(x_b x x_c)/dx_c = [x_b]_x
            add(a, b, -cross(node(x, c)) / 6.0);
            add(a, c, cross(node(x, b)) / 6.0);
        }
}

void addCavityVolumeHessian(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x, double scale, Eigen::MatrixXd& H) {
    forEachCavityVolumeHessianBlock(triangles, x, [&](int a, int b, const Eigen::Matrix3d& B) { H.block<3, 3>(3 * a, 3 * b) += scale * B; });
}

SurfaceCheck checkClosedSurface(const std::vector<Triangle>& triangles) {
    SurfaceCheck check;
    std::map<std::pair<int, int>, int> directed;  // (i, j) -> how many triangles traverse i -> j
    for (const Triangle& t : triangles) {
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
            ++check.degenerateTriangles;
            continue;
        }
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    }
    std::string open, inconsistent, nonManifold;
    auto note = [](std::string& list, int& count, int i, int j) {
        if (++count <= 3) list += (list.empty() ? "" : ", ") + std::to_string(i) + "-" + std::to_string(j);
    };
    for (const auto& [edge, count] : directed) {
        const auto [i, j] = edge;
        const auto reverse = directed.find({j, i});
        const int back = reverse == directed.end() ? 0 : reverse->second;
        if (count + back > 2) {
            if (i < j) note(nonManifold, check.nonManifoldEdges, i, j);
        } else if (count == 2) {
            note(inconsistent, check.inconsistentEdges, i, j);
        } else if (back == 0) {
            note(open, check.openEdges, i, j);
        }
    }
    check.closed = check.openEdges == 0;
    check.consistent = check.inconsistentEdges == 0 && check.nonManifoldEdges == 0;
    auto add = [&](int count, const std::string& what, const std::string& list) {
        if (count == 0) return;
        check.describe += (check.describe.empty() ? "" : "; ") + std::to_string(count) + " " + what + (list.empty() ? "" : " (" + list + (count > 3 ? ", ..." : "") + ")");
    };
    add(check.openEdges, "open edges used by one triangle only", open);
    add(check.inconsistentEdges, "edges two triangles traverse the same way (their orientations disagree)", inconsistent);
    add(check.nonManifoldEdges, "edges shared by more than two triangles", nonManifold);
    add(check.degenerateTriangles, "degenerate triangles (a repeated node)", "");
    return check;
}

std::vector<Triangle> calcTetBoundary(const std::vector<std::array<int, 4>>& tetrahedra, const Eigen::VectorXd& x) {
    // Each face by its sorted nodes: how many tetrahedra have it, the first one's nodes and opposite node.
    struct Face {
        Triangle nodes;
        int opposite;
        int count;
    };
    std::map<Triangle, Face> faces;
    static const int kFace[4][4] = {{1, 2, 3, 0}, {0, 2, 3, 1}, {0, 1, 3, 2}, {0, 1, 2, 3}};
    for (const auto& t : tetrahedra)
        for (const auto& f : kFace) {
            const Triangle nodes{t[f[0]], t[f[1]], t[f[2]]};
            Triangle key = nodes;
            std::sort(key.begin(), key.end());
            ++faces.try_emplace(key, Face{nodes, t[f[3]], 0}).first->second.count;
        }
    auto p = [&](int i) { return Eigen::Vector3d(x.segment<3>(3 * i)); };
    std::vector<Triangle> boundary;
    for (const auto& [key, face] : faces) {
        if (face.count != 1) continue;
        Triangle n = face.nodes;
        const Eigen::Vector3d normal = (p(n[1]) - p(n[0])).cross(p(n[2]) - p(n[0]));
        if (normal.dot(p(face.opposite) - p(n[0])) > 0) std::swap(n[1], n[2]);
        boundary.push_back(n);
    }
    return boundary;
}

}  // namespace soro::fem
