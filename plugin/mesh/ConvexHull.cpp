#include "mesh/ConvexHull.h"

#include <Eigen/SVD>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

// Last: Qhull's header defines macros (True, False, FORALLfacets, ...)
#include <libqhull_r/libqhull_r.h>

namespace soro::mesh {

namespace {

// Qhull's message stream: an in-memory FILE, so that nothing reaches stdout or stderr
class MessageStream {
public:
    MessageStream() : file_(open_memstream(&buffer_, &size_)) {
        if (!file_) throw std::runtime_error("calcConvexHull: cannot open an in-memory stream for Qhull's messages");
    }
    ~MessageStream() {
        std::fclose(file_);
        std::free(buffer_);
    }
    MessageStream(const MessageStream&) = delete;
    MessageStream& operator=(const MessageStream&) = delete;

    FILE* get() const { return file_; }

    // The first line written so far ("" if none)
    std::string firstLine() {
        std::fflush(file_);
        const std::string text(buffer_ ? buffer_ : "", size_);
        return text.substr(0, text.find('\n'));
    }

private:
    char* buffer_ = nullptr;
    std::size_t size_ = 0;
    FILE* file_ = nullptr;
};

// One Qhull computation: its own state (the reentrant API), freed on every path
class QhullRun {
public:
    explicit QhullRun(FILE* messages) : qh_(std::make_unique<qhT>()) {
        qhT* qh = qh_.get();
        QHULL_LIB_CHECK  // the header matches the library
        qh_zero(qh, messages);
    }
    ~QhullRun() { release(); }
    QhullRun(const QhullRun&) = delete;
    QhullRun& operator=(const QhullRun&) = delete;

    qhT* get() { return qh_.get(); }

    // Frees Qhull's memory (long, then short) once; returns the bytes Qhull reports as not freed
    int release() {
        if (!released_) {
            qh_freeqhull(qh_.get(), !qh_ALL);
            int leakedPieces = 0;
            qh_memfreeshort(qh_.get(), &leakedPieces, &leakedBytes_);
            released_ = true;
        }
        return leakedBytes_;
    }

private:
    std::unique_ptr<qhT> qh_;
    bool released_ = false;
    int leakedBytes_ = 0;
};

std::string countPoints(std::size_t n) {
    return std::to_string(n) + (n == 1 ? " point" : " points");
}

// Affine dimension of the points: singular values of p_i - p_0 above 1e-12 of the largest
// (relative to a point, not the mean, so that coincident points give exact zeros)
int calcAffineDimension(const std::vector<Eigen::Vector3d>& points) {
    Eigen::MatrixX3d relative(points.size(), 3);
    for (std::size_t i = 0; i < points.size(); ++i) relative.row(i) = (points[i] - points[0]).transpose();
    const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::MatrixX3d>(relative).singularValues();
    if (!(s(0) > 0)) return 0;
    int dimension = 0;
    for (int k = 0; k < 3; ++k)
        if (s(k) > 1e-12 * s(0)) ++dimension;
    return dimension;
}

}  // namespace

ConvexHull calcConvexHull(const std::vector<Eigen::Vector3d>& points) {
    // Every coordinate finite
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i].allFinite()) continue;
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "calcConvexHull: point %zu (%g %g %g) is not finite", i, points[i].x(),
                      points[i].y(), points[i].z());
        throw std::invalid_argument(buffer);
    }
    if (points.size() > static_cast<std::size_t>(INT_MAX))
        throw std::invalid_argument("calcConvexHull: " + countPoints(points.size()) + " (Qhull takes at most " +
                                    std::to_string(INT_MAX) + ")");
    const int n = static_cast<int>(points.size());

    // Fewer than 4 points: no 3-D hull (and Qhull would take 0 points as a request to initialise only)
    ConvexHull hull;
    if (n < 4) {
        hull.degenerate = true;
        hull.note = "only " + countPoints(n) + " (a 3-D hull needs at least 4)";
        return hull;
    }

    // Qhull reads a contiguous x y z array; options: triangulated output (Qt), area and volume (FA)
    std::vector<coordT> coordinates(3 * points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        for (int k = 0; k < 3; ++k) coordinates[3 * i + k] = points[i](k);
    MessageStream messages;
    QhullRun run(messages.get());
    qhT* qh = run.get();
    char options[] = "qhull Qt FA";
    const int exitCode = qh_new_qhull(qh, 3, n, coordinates.data(), False, options, nullptr, messages.get());

    // A hull: Qhull's totals and counts, read before its memory is freed
    if (exitCode == 0) {
        hull.volume = qh->totvol;
        hull.area = qh->totarea;
        hull.vertexCount = qh->num_vertices;
        hull.facetCount = qh->num_facets;
        const int leakedBytes = run.release();
        // Qhull's warning (a narrow initial hull: the points nearly span fewer than 3 dimensions)
        const std::string qhullLine = messages.firstLine();
        if (qhullLine.rfind("QH7089", 0) == 0)
            hull.note = "the " + countPoints(n) + " are nearly flat (Qhull QH7089: the initial hull is narrow)";
        else if (!qhullLine.empty())
            hull.note = "Qhull: " + qhullLine;
        if (leakedBytes != 0)
            hull.note += (hull.note.empty() ? "" : "; ") + std::string("Qhull did not free ") +
                         std::to_string(leakedBytes) + " bytes";
        return hull;
    }
    run.release();

    // No hull: explain by the dimension the points span, with Qhull's error code (QHnnnn)
    const std::string qhullLine = messages.firstLine();
    std::string qhullCode = qhullLine.substr(0, qhullLine.find(' '));
    if (qhullCode.rfind("QH", 0) != 0) qhullCode = "exit code " + std::to_string(exitCode);
    const bool qhullFoundFlat = qhullCode == "QH6154";  // "Initial simplex is flat"
    const int dimension = calcAffineDimension(points);
    if (dimension == 3 && !qhullFoundFlat)
        throw std::runtime_error("calcConvexHull: Qhull failed on " + countPoints(n) + ": " + qhullLine);
    static const char* const shapes[] = {"coincide", "are collinear", "are coplanar", "are nearly coplanar"};
    const std::string why = dimension < 3 ? "hull of dimension " + std::to_string(dimension) + " < 3"
                                          : "flat within Qhull's roundoff";
    hull.degenerate = true;
    hull.note = "the " + countPoints(n) + " " + shapes[dimension] + " (" + why + ", Qhull " + qhullCode + ")";
    return hull;
}

}  // namespace soro::mesh
