#include "dodeca/allocation/hull.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cstdio>
#include <string>

#include "dodeca/status.hpp"

namespace dodeca::allocation {
namespace {

/// RAII for one qhull run; qhull's messages go to /dev/null (the library never prints).
class QhullRun {
 public:
  QhullRun(const Eigen::MatrixXd& pts, const char* flags) : coords_(pts) {
    devnull_ = std::fopen("/dev/null", "w");
    qh_zero(&qh_, devnull_);
    char cmd[64];
    std::snprintf(cmd, sizeof cmd, "qhull %s", flags);
    exitcode_ = qh_new_qhull(&qh_, static_cast<int>(pts.rows()), static_cast<int>(pts.cols()), coords_.data(), False,
                             cmd, nullptr, devnull_);
  }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
    if (devnull_ != nullptr) std::fclose(devnull_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  qhT* qh() { return &qh_; }
  int exitcode() const { return exitcode_; }

 private:
  Eigen::MatrixXd coords_;  // column-major d × N = qhull's row-per-point layout
  qhT qh_;
  FILE* devnull_ = nullptr;
  int exitcode_ = 0;
};

}  // namespace

Hull convex_hull(const Eigen::MatrixXd& points) {
  const int d = static_cast<int>(points.rows());
  if (d < 2 || points.cols() <= d)
    throw InputError("convex_hull: points: need d >= 2 rows and more than d columns, got " + std::to_string(d) + " x " +
                     std::to_string(points.cols()));
  if (!points.allFinite()) throw InputError("convex_hull: points: must be finite");
  QhullRun run(points, "Qt FA");
  if (run.exitcode() != 0)
    throw SolverError("convex_hull: qhull failed with exit code " + std::to_string(run.exitcode()) +
                      " (the points are not full-dimensional, e.g. a flat projection)");
  qhT* qh = run.qh();
  Hull h;
  std::vector<Eigen::VectorXd> normals;
  std::vector<double> offsets;
  facetT* facet;
  FORALLfacets {
    Eigen::VectorXd nv(d);
    for (int k = 0; k < d; ++k) nv(k) = facet->normal[k];
    normals.push_back(nv);
    offsets.push_back(facet->offset);
    std::vector<int> fv;
    vertexT *vertex, **vertexp;
    FOREACHvertex_(facet->vertices) fv.push_back(qh_pointid(qh, vertex->point));
    h.facet_vertices.push_back(fv);
  }
  vertexT* vertex;
  FORALLvertices h.vertices.push_back(qh_pointid(qh, vertex->point));
  h.normals.resize(d, static_cast<Eigen::Index>(normals.size()));
  h.offsets.resize(static_cast<Eigen::Index>(offsets.size()));
  for (std::size_t f = 0; f < normals.size(); ++f) {
    h.normals.col(static_cast<Eigen::Index>(f)) = normals[f];
    h.offsets(static_cast<Eigen::Index>(f)) = offsets[f];
  }
  h.volume = qh->totvol;
  return h;
}

Eigen::MatrixXd polytope_vertices(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  if (A.rows() != b.size())
    throw InputError("polytope_vertices: b: expected " + std::to_string(A.rows()) + " entries (rows of A), got " +
                     std::to_string(b.size()));
  if (!(b.array() > 0.0).all()) throw InputError("polytope_vertices: b: need every entry > 0 (origin interior)");
  Eigen::MatrixXd Y = (A.array().colwise() / b.array()).matrix().transpose();  // d × m polar points
  const Hull h = convex_hull(Y);
  if (((h.offsets.array()) >= 0.0).any()) {
    throw InputError("polytope_vertices: A, b: the polyhedron is unbounded (origin not inside the polar hull)");
  }
  Eigen::MatrixXd V(A.cols(), h.offsets.size());
  for (Eigen::Index f = 0; f < h.offsets.size(); ++f) V.col(f) = -h.normals.col(f) / h.offsets(f);
  return V;
}

}  // namespace dodeca::allocation
