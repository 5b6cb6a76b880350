// A mesh size that varies over the surface, for meshing a .geo adaptively (the accuracy loop's
// refinement where the error estimate says, src/app/accuracy.cpp): sizes given at sample points
// (the centroids of an earlier mesh's triangles); the size at a point is the nearest sample's.
// gmsh meshes with it through its size callback (MeshReadOptions::size_field).
#pragma once

#include <array>
#include <vector>

namespace thinshell {

class SizeField {
public:
  SizeField() = default;
  /// points and sizes of the same length (> 0); throws std::invalid_argument otherwise.
  SizeField(std::vector<std::array<double, 3>> points, std::vector<double> sizes);
  bool empty() const { return points_.empty(); }
  /// The size of the sample nearest to (x, y, z), times scale().
  double at(double x, double y, double z) const;
  double min() const { return scale_ * min_; }
  double max() const { return scale_ * max_; }
  /// Every size times f: the same mesh shape, finer or coarser.
  void set_scale(double f) { scale_ = f; }
  double scale() const { return scale_; }
  /// Limit the sizes' growth from sample to sample: no size above a neighbour's plus `g` times
  /// their distance (the samples of the same and the adjacent buckets), so that the mesh is
  /// graded instead of jumping where the field does.
  void limit_gradation(double g);

private:
  std::vector<std::array<double, 3>> points_;
  std::vector<double> sizes_;
  double min_ = 0, max_ = 0, scale_ = 1;
  // A uniform grid of buckets over the samples' bounding box.
  std::array<double, 3> lo_{}, cell_{};
  std::array<int, 3> n_{};
  std::vector<int> start_, items_; ///< bucket b holds items_[start_[b] .. start_[b + 1])
  int bucket(const std::array<int, 3> &c) const { return (c[2] * n_[1] + c[1]) * n_[0] + c[0]; }
  /// The grid cell holding a point (clamped to the grid).
  std::array<int, 3> cell_of(const std::array<double, 3> &q) const;
};

/// The size field of an adapted mesh (Zienkiewicz and Zhu's equidistribution of the error,
/// docs/guide/accuracy.md#adaptive-refinement): from each triangle's centroid, area A_T and
/// error estimate eta_T, with eta_T ~ h_T^(p + 1) (p = 1: the resultants' error O(h) in the
/// energy norm over an area O(h^2)), the sizes that give every triangle the same error with
/// about `triangles` triangles: h_T' = h_T (eta* / eta_T)^(1 / (p + 1)), h_T the side of the
/// equilateral triangle of area A_T, eta* from sum_T (h_T / h_T')^2 = triangles; each size
/// within [h_T / max_refine, max_coarsen h_T]; then graded (limit_gradation(gradation): a
/// size grows by at most 0.3 per unit distance, neighbouring triangles' sizes about 1.3 apart).
/// Without the grading the nearest-sample field jumps from triangle to triangle, and the
/// recovered moment at a clamped edge converged irregularly on the adapted meshes (errors
/// -4.5e-3, +1.0e-3, -2.5e-3, +2.0e-4 from 7e3 to 3.9e5 unknowns; graded: -1.2e-2, -2.6e-3,
/// -2.5e-4 from 7e3 to 1.8e5).
SizeField adapted_size_field(const std::vector<std::array<double, 3>> &centroids,
                             const std::vector<double> &areas, const std::vector<double> &eta,
                             double triangles, double p = 1.0, double max_refine = 4.0,
                             double max_coarsen = 2.0, double gradation = 0.3);

} // namespace thinshell
