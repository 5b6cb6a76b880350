// A mesh size field from samples: nearest-sample lookup in a grid of buckets
// (thinshell/mesh/size_field.hpp).
#include "thinshell/mesh/size_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace thinshell {

SizeField::SizeField(std::vector<std::array<double, 3>> points, std::vector<double> sizes)
    : points_(std::move(points)), sizes_(std::move(sizes)) {
  if (points_.size() != sizes_.size() || points_.empty())
    throw std::invalid_argument("SizeField: one size per point, at least one point");
  min_ = *std::min_element(sizes_.begin(), sizes_.end());
  max_ = *std::max_element(sizes_.begin(), sizes_.end());
  if (!(min_ > 0) || !std::isfinite(max_))
    throw std::invalid_argument("SizeField: the sizes must be positive and finite");
  std::array<double, 3> hi{};
  for (int d = 0; d < 3; ++d) {
    lo_[d] = std::numeric_limits<double>::infinity();
    hi[d] = -lo_[d];
  }
  for (const auto &p : points_)
    for (int d = 0; d < 3; ++d) {
      lo_[d] = std::min(lo_[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  // About two samples per bucket on a surface: the box's largest extent over sqrt(n / 2)
  // buckets, the same cell length in every direction.
  double extent = 0;
  for (int d = 0; d < 3; ++d)
    extent = std::max(extent, hi[d] - lo_[d]);
  const double per_side = std::max(1.0, std::sqrt(points_.size() / 2.0));
  const double len = extent > 0 ? extent / per_side : 1.0;
  for (int d = 0; d < 3; ++d) {
    cell_[d] = len;
    n_[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo_[d]) / len)) + 1);
  }
  const std::size_t nb = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  std::vector<int> of(points_.size());
  start_.assign(nb + 1, 0);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    of[i] = bucket(cell_of(points_[i]));
    ++start_[of[i] + 1];
  }
  for (std::size_t b = 0; b < nb; ++b)
    start_[b + 1] += start_[b];
  items_.assign(points_.size(), 0);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points_.size(); ++i)
    items_[fill[of[i]]++] = static_cast<int>(i);
}

std::array<int, 3> SizeField::cell_of(const std::array<double, 3> &q) const {
  std::array<int, 3> c;
  for (int d = 0; d < 3; ++d)
    c[d] = std::clamp(static_cast<int>(std::floor((q[d] - lo_[d]) / cell_[d])), 0, n_[d] - 1);
  return c;
}

double SizeField::at(double x, double y, double z) const {
  const std::array<int, 3> c = cell_of({x, y, z});
  double best = std::numeric_limits<double>::infinity();
  int found = -1;
  // Rings of buckets around q's: done once the ring's nearest possible point is farther than
  // the best so far.
  const int rings = std::max({n_[0], n_[1], n_[2]});
  for (int r = 0; r <= rings; ++r) {
    if (found >= 0) {
      const double reach = (r - 1) * std::min({cell_[0], cell_[1], cell_[2]});
      if (reach > 0 && reach * reach > best) break;
    }
    for (int k = c[2] - r; k <= c[2] + r; ++k)
      for (int j = c[1] - r; j <= c[1] + r; ++j)
        for (int i = c[0] - r; i <= c[0] + r; ++i) {
          if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;
          if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
          const int b = bucket({i, j, k});
          for (int s = start_[b]; s < start_[b + 1]; ++s) {
            const auto &p = points_[items_[s]];
            const double d2 =
                (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) + (p[2] - z) * (p[2] - z);
            if (d2 < best) {
              best = d2;
              found = items_[s];
            }
          }
        }
  }
  return scale_ * (found >= 0 ? sizes_[found] : max_);
}

void SizeField::limit_gradation(double g) {
  // Sweeps until no size falls: a bound travels at least one sample a sweep, so as many sweeps
  // as samples always suffice (Bellman and Ford); a few do in practice.
  for (std::size_t pass = 0; pass < points_.size(); ++pass) {
    bool changed = false;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const auto &p = points_[i];
      const std::array<int, 3> c = cell_of(p);
      for (int k = std::max(0, c[2] - 1); k <= std::min(n_[2] - 1, c[2] + 1); ++k)
        for (int j = std::max(0, c[1] - 1); j <= std::min(n_[1] - 1, c[1] + 1); ++j)
          for (int l = std::max(0, c[0] - 1); l <= std::min(n_[0] - 1, c[0] + 1); ++l) {
            const int b = bucket({l, j, k});
            for (int s = start_[b]; s < start_[b + 1]; ++s) {
              const auto &q = points_[items_[s]];
              const double d =
                  std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                            (p[2] - q[2]) * (p[2] - q[2]));
              const double bound = sizes_[items_[s]] + g * d;
              if (sizes_[i] > bound * (1 + 1e-12)) {
                sizes_[i] = bound;
                changed = true;
              }
            }
          }
    }
    if (!changed) break;
  }
  min_ = *std::min_element(sizes_.begin(), sizes_.end());
  max_ = *std::max_element(sizes_.begin(), sizes_.end());
}

SizeField adapted_size_field(const std::vector<std::array<double, 3>> &centroids,
                             const std::vector<double> &areas, const std::vector<double> &eta,
                             double triangles, double p, double max_refine, double max_coarsen,
                             double gradation) {
  const std::size_t n = centroids.size();
  if (n == 0 || areas.size() != n || eta.size() != n || !(triangles > 0) || !(p > 0))
    throw std::invalid_argument("adapted_size_field: one area and estimate per centroid");
  const double side = 2.0 / std::sqrt(std::sqrt(3.0)); // equilateral side of unit area
  // eta_T ~ h_T^(p + 1); equal errors eta* everywhere: h_T' = h_T (eta* / eta_T)^(1 / (p + 1)),
  // and sum_T (h_T / h_T')^2 = triangles gives eta*^(2 / (p + 1)) = sum_T eta_T^(2 / (p + 1)) /
  // triangles.
  const double e = 2.0 / (p + 1);
  double sum = 0;
  for (std::size_t t = 0; t < n; ++t)
    if (eta[t] > 0) sum += std::pow(eta[t], e);
  const double star_e = sum / triangles; // eta*^(2 / (p + 1))
  std::vector<double> sizes(n);
  for (std::size_t t = 0; t < n; ++t) {
    const double h = side * std::sqrt(std::max(areas[t], 0.0));
    double f = max_coarsen; // no error: as coarse as allowed
    if (sum > 0 && eta[t] > 0) f = std::pow(star_e / std::pow(eta[t], e), 0.5);
    sizes[t] = h * std::clamp(f, 1.0 / max_refine, max_coarsen);
  }
  SizeField field(centroids, sizes);
  if (gradation > 0) field.limit_gradation(gradation);
  return field;
}

} // namespace thinshell
