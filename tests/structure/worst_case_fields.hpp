#pragma once
// The quadrotor's frame under its worst-case member load (the sigma2 forces of eq. 31), with
// the displacement, axial-load and force fields of the exports and pictures (shared by the
// structure and render tests).

#include <memory>

#include "dodeca/config/builtins.hpp"
#include "dodeca/structure/frame_export.hpp"
#include "dodeca/structure/indicators.hpp"

namespace dodeca::structure {

struct Worst {
  std::unique_ptr<FrameAnalysis> fa;
  FrameFields fields;
};

inline Worst quadrotor_worst() {
  Worst w;
  w.fa = make_frame_analysis(builtin("quadrotor"));
  const StructureResult r = analyze(*w.fa);
  const int nj = w.fa->num_joints();
  const MatrixX v = w.fa->displacements(w.fa->forces_to_load(r.sigma2_forces));
  w.fields.displacement = Eigen::Map<const MatrixX>(w.fa->translations(v).eval().data(), 3, nj);
  w.fields.axial_load = w.fa->axial_loads(v).col(0);
  w.fields.force = Eigen::Map<const MatrixX>(r.sigma2_forces.data(), 3, nj);
  return w;
}

}  // namespace dodeca::structure
