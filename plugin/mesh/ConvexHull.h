#pragma once
// Convex hull of a 3-D point cloud (numerics layer: no Simbody header, built with NDEBUG), e.g. the
// effector positions reached in a design sweep, whose hull volume is the workspace volume.
//
// calcConvexHull() hands the points to Qhull (the reentrant C library qhull_r of Debian's
// libqhull-dev, http://www.qhull.org) with the options "qhull Qt FA":
//   Qt  triangulated output. Qhull merges coplanar facets by default (a cube face is one facet
//       with 4 vertices); Qt splits every merged facet into triangles, so facetCount is the number
//       of triangles of the hull surface whatever the input (for a closed triangulated surface of
//       V vertices, F = 2V - 4: 12 for a cube). Triangulating does not move any point, unlike the
//       joggle option QJ, so volume and area are those of the exact input.
//   FA  Qhull computes the total facet area and the enclosed volume (qh_getarea):
//         area   = sum_f A_f                                 (units^2)
//         volume = sum_f A_f (-d_f) / 3                      (units^3)
//       where A_f is the area of facet f and d_f < 0 the signed distance of Qhull's interior point
//       to the plane of f. With soro's units (mm), volume is in mm^3 and area in mm^2.
// Default precision handling otherwise (pre-merge 'C-0'): a point within Qhull's roundoff
// tolerance of a facet (e.g. the centre of a cube face) is a coplanar point, not a vertex.
//
// Degenerate inputs are not errors: the result has volume = area = 0, vertexCount = facetCount = 0,
// degenerate = true and `note` gives the reason in one line, for
//   - fewer than 4 points            "only 3 points (a 3-D hull needs at least 4)"
//   - all points coincident          "the 5 points coincide (hull of dimension 0 < 3, Qhull QH6421)"
//   - all points collinear           "the 10 points are collinear (hull of dimension 1 < 3, Qhull QH6154)"
//   - all points coplanar            "the 57 points are coplanar (hull of dimension 2 < 3, Qhull QH6154)"
// Qhull finds the initial simplex flat (QH6154) when the points' thickness is below about 1e-15 of
// their extent (its roundoff), or fails otherwise on coincident points; the dimension in the note
// is the number of singular values of the points p_i - p_0 above 1e-12 of the largest.
// A thin but not flat set (thickness about 1e-14 to 1e-8 of the extent) is a regular hull with
// its small volume, and `note` keeps Qhull's warning: "the 4 points are nearly flat (Qhull QH7089:
// the initial hull is narrow)". Otherwise `note` is empty for a regular hull.
// Nothing is printed: Qhull's messages go to an in-memory stream (open_memstream).
//
// Thread-safe: every call has its own Qhull state (qhT), so calls may run concurrently.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace soro::mesh {

struct ConvexHull {
    double volume = 0;        // enclosed volume, units^3 (mm^3 in soro)
    double area = 0;          // surface area, units^2 (mm^2)
    int vertexCount = 0;      // input points that are hull vertices
    int facetCount = 0;       // triangles of the triangulated hull surface (Qt): 2 vertexCount - 4
    bool degenerate = false;  // fewer than 4 points, or all coincident, collinear or coplanar
    std::string note;         // why the hull is degenerate, or Qhull's warning ("" for a regular hull)
};

// The convex hull of `points` (any order; duplicates and interior points allowed).
// Throws std::invalid_argument naming the 0-based index of the first point with a NaN or infinite
// coordinate, or if there are more points than Qhull can index (INT_MAX); std::runtime_error if
// Qhull fails on points that span three dimensions (not expected; the message is Qhull's first
// line) or if no in-memory stream can be opened for its messages.
ConvexHull calcConvexHull(const std::vector<Eigen::Vector3d>& points);

}  // namespace soro::mesh
