#include "handeye/core/irls.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "handeye/core/avx2_clone.hpp"
#include "handeye/core/dual_quaternion_fit.hpp"
#include "handeye/core/pose.hpp"
#include "handeye/core/small_buffer.hpp"

namespace handeye {
namespace {

// sqrt(χ²₃ median / 3): the median of |e|/σ_rms for isotropic Gaussian residuals.
constexpr double kMedianToRms = 0.88808;  // sqrt(2.365974 / 3)

// The warm rotation refinement of the fits before the last stops after a Newton step below this
// (rad): its error, of order the step's square, is a small part of that step and the next
// iteration's step removes it. The fit that converges took a step below the tolerance, so its
// rotation is exact to rounding; the fit at max_iterations refines to rounding.
constexpr double kIntermediateSettledStep = 1e-3;

// Points per solve kept on the stack (a few dozen usually): per-solve buffers of up to this many
// entries per point cost no heap allocation.
constexpr std::size_t kSmall = 64;

// The correspondences as coordinate columns, so that the per-iteration residual pass runs over
// contiguous arrays and vectorizes across points.
class PointColumns {
 public:
  PointColumns(std::span<const Eigen::Vector3d> camera, std::span<const Eigen::Vector3d> end)
      : n_(camera.size()), data_(6 * camera.size()) {
    double* const d = data_.data();
    for (std::size_t i = 0; i < n_; ++i)
      for (int a = 0; a < 3; ++a) {
        d[static_cast<std::size_t>(a) * n_ + i] = camera[i][a];
        d[static_cast<std::size_t>(a + 3) * n_ + i] = end[i][a];
      }
  }

  // |e_i|² of residual (17) at x into out[0, n) (which must not overlap the columns), and their
  // sum: lane k of four partial sums takes the points i = k mod 4 of the whole groups, lane 0 the
  // rest, then (s0 + s1) + (s2 + s3), the order of scale_of_squared's sum. Written with GCC's
  // vector extension (with an AVX2 clone, four points per instruction): the compiler does not
  // vectorize a sum that it would have to reorder, and the plain loop with the sum in it ran
  // scalar.
  HANDEYE_AVX2_CLONE double squared_errors_sum(const Eigen::Isometry3d& x,
                                               double* __restrict out) const {
    using Lanes = double __attribute__((vector_size(32)));
    const Eigen::Matrix3d& r = x.linear();
    const Eigen::Vector3d t = x.translation();
    const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1),
                 r12 = r(1, 2), r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
    const double t0 = t.x(), t1 = t.y(), t2 = t.z();
    const double* __restrict const cx = data_.data();
    const double* __restrict const cy = cx + n_;
    const double* __restrict const cz = cy + n_;
    const double* __restrict const ex = cz + n_;
    const double* __restrict const ey = ex + n_;
    const double* __restrict const ez = ey + n_;
    const std::size_t n = n_;
    Lanes sum = {0.0, 0.0, 0.0, 0.0};
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      Lanes x0, x1, x2, y0, y1, y2;  // unaligned loads
      std::memcpy(&x0, cx + i, sizeof x0);
      std::memcpy(&x1, cy + i, sizeof x1);
      std::memcpy(&x2, cz + i, sizeof x2);
      std::memcpy(&y0, ex + i, sizeof y0);
      std::memcpy(&y1, ey + i, sizeof y1);
      std::memcpy(&y2, ez + i, sizeof y2);
      const Lanes dx = y0 - (r00 * x0 + r01 * x1 + r02 * x2 + t0);
      const Lanes dy = y1 - (r10 * x0 + r11 * x1 + r12 * x2 + t1);
      const Lanes dz = y2 - (r20 * x0 + r21 * x1 + r22 * x2 + t2);
      const Lanes e2 = dx * dx + dy * dy + dz * dz;
      std::memcpy(out + i, &e2, sizeof e2);
      sum += e2;
    }
    double s0 = sum[0];
    for (; i < n; ++i) {
      const double dx = ex[i] - (r00 * cx[i] + r01 * cy[i] + r02 * cz[i] + t0);
      const double dy = ey[i] - (r10 * cx[i] + r11 * cy[i] + r12 * cz[i] + t1);
      const double dz = ez[i] - (r20 * cx[i] + r21 * cy[i] + r22 * cz[i] + t2);
      out[i] = dx * dx + dy * dy + dz * dz;
      s0 += out[i];
    }
    return (s0 + sum[1]) + (sum[2] + sum[3]);
  }

 private:
  std::size_t n_;
  SmallBuffer<double, 6 * kSmall> data_;  // cx, cy, cz, ex, ey, ez, n each
};

// The median scale of f(v) over the values in `values` (reordered), f non-decreasing: the order
// statistics of f(v) are f of those of v, so f is applied to the middle one or two only.
template <typename F>
double median_scale(std::vector<double>& values, F f) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  double median = f(*middle);
  if (values.size() % 2 == 0)
    median = 0.5 * (median + f(*std::max_element(values.begin(), middle)));
  return median / kMedianToRms;
}

// residual_scale from |e_i|²: the RMS needs no square root.
double scale_of_squared(ResidualScale scale, std::span<const double> error_sq,
                        std::span<const double> prior, std::vector<double>& scratch) {
  const bool unit = prior.empty();
  if (scale == ResidualScale::rms) {
    // Four partial sums: one chain of n dependent additions was the IRLS step's longest latency.
    // (With every prior weight 1, IRLS takes the sum from its residual pass and does not come
    // here.)
    std::array<double, 4> sum{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < error_sq.size(); ++i)
      if (unit || prior[i] != 0.0) {
        sum[i % 4] += error_sq[i];
        ++n;
      }
    const double total = (sum[0] + sum[1]) + (sum[2] + sum[3]);
    return n == 0 ? 0.0 : std::sqrt(total / static_cast<double>(n));
  }
  // The median of |e_i| as the square root of the median of |e_i|²: two roots, not n.
  scratch.clear();
  for (std::size_t i = 0; i < error_sq.size(); ++i)
    if (unit || prior[i] != 0.0) scratch.push_back(error_sq[i]);
  return median_scale(scratch, [](double v) { return std::sqrt(v); });
}

// Writes every i in [0, n) with !(values[i] <= limit) (NaN included) to out, ascending, and
// returns their count. Nearly every point sits in the flat core: eight are tested per branch, as
// two vector comparisons (GCC's vector extension) and one reduction of their lanes.
HANDEYE_AVX2_CLONE std::size_t indices_above(const double* values, std::size_t n, double limit,
                                             std::size_t* out) {
  using Lanes = double __attribute__((vector_size(32)));
  const Lanes bound = {limit, limit, limit, limit};
  std::size_t count = 0, i = 0;
  for (; i + 8 <= n; i += 8) {
    Lanes a, b;
    std::memcpy(&a, values + i, sizeof a);
    std::memcpy(&b, values + i + 4, sizeof b);
    const auto inside = (a <= bound) & (b <= bound);  // all bits set where both are inside
    if ((inside[0] & inside[1] & inside[2] & inside[3]) == -1) [[likely]]
      continue;
    for (std::size_t k = i; k < i + 8; ++k)
      if (!(values[k] <= limit)) out[count++] = k;
  }
  for (; i < n; ++i)
    if (!(values[i] <= limit)) out[count++] = i;
  return count;
}

// A list of up to `capacity` point indices, in place for up to N, on the heap beyond.
template <std::size_t N>
class SmallIndexList {
 public:
  explicit SmallIndexList(std::size_t capacity) : data_(capacity) {}
  void push_back(std::size_t i) { data_.data()[size_++] = i; }
  void clear() { size_ = 0; }
  std::size_t size() const { return size_; }
  const std::size_t* begin() const { return data_.data(); }
  const std::size_t* end() const { return data_.data() + size_; }

 private:
  SmallBuffer<std::size_t, N> data_;
  std::size_t size_ = 0;
};

}  // namespace

RigidFit fit_rigid(RigidFitKind kind, std::span<const Eigen::Vector3d> camera,
                   std::span<const Eigen::Vector3d> end, std::span<const double> weights) {
  return kind == RigidFitKind::svd ? fit_rigid_svd(camera, end, weights)
                                   : fit_rigid_dual_quaternion(camera, end, weights);
}

double transform_change(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() +
         rotation_angle_between(a.linear(), b.linear());
}

double residual_scale(ResidualScale scale, std::span<const double> errors,
                      std::span<const double> prior, std::vector<double>& scratch) {
  const bool unit = prior.empty();
  if (scale == ResidualScale::rms) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (!unit && prior[i] == 0.0) continue;
      sum += errors[i] * errors[i];
      ++n;
    }
    return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
  }
  scratch.clear();
  for (std::size_t i = 0; i < errors.size(); ++i)
    if (unit || prior[i] != 0.0) scratch.push_back(errors[i]);
  return median_scale(scratch, [](double v) { return v; });
}

IrlsResult iterate_reweighted(std::span<const Eigen::Vector3d> camera,
                              std::span<const Eigen::Vector3d> end, std::span<const double> prior,
                              const IrlsOptions& options) {
  const std::size_t n = camera.size();
  const bool unit = prior.empty();
  IrlsResult result;
  std::vector<double> weights(n, 1.0), scratch;
  if (options.scale == ResidualScale::median) scratch.reserve(n);  // the RMS needs none
  // |e|² and the points whose weight differs from their prior: on the stack for the usual few
  // dozen points (two heap allocations fewer per solve), on the heap beyond.
  SmallBuffer<double, kSmall> error_sq_buffer(n);
  const std::span<double> error_sq(error_sq_buffer.data(), n);
  SmallIndexList<kSmall> moved(n);
  SmallBuffer<std::size_t, kSmall> above(n);  // the points outside the flat core
  if (!unit) std::copy(prior.begin(), prior.end(), weights.begin());
  const bool svd = options.fit == RigidFitKind::svd;
  const RigidFitSums prior_sums = svd ? rigid_fit_sums(camera, end, prior) : RigidFitSums{};
  const PointColumns columns(camera, end);
  const double flat = options.weight.flat_limit();

  const bool unit_rms = unit && options.scale == ResidualScale::rms;
  const double inv_n = n == 0 ? 0.0 : 1.0 / static_cast<double>(n);
  // Returns σ². Each re-weighting sits on the chain from one fit to the next, so it works with σ²
  // and u² = |e|²/σ²: the flat core is |e|² <= k0²σ², and the Danish weight needs u² only; no
  // square root or division waits between the residual pass and the weights.
  auto reweight = [&](const Eigen::Isometry3d& x) {
    double sigma_sq;
    if (unit_rms) {
      // σ² = Σ|e|²/n from the residual pass itself.
      sigma_sq = columns.squared_errors_sum(x, error_sq.data()) * inv_n;
    } else {
      columns.squared_errors_sum(x, error_sq.data());
      const double sigma = scale_of_squared(options.scale, error_sq, prior, scratch);
      sigma_sq = sigma * sigma;
    }
    // Every weight back to its prior (only the moved ones differ from it), then w(u) for the
    // points outside the flat core (a zero prior stays zero). σ = 0 only for exact data: nothing
    // to down-weight.
    double* const wt = weights.data();
    for (std::size_t i : moved) wt[i] = unit ? 1.0 : prior[i];
    moved.clear();
    if (!(sigma_sq > 0.0)) return sigma_sq;
    const double flat_sq = flat * flat * sigma_sq;
    const double inv_sigma_sq = 1.0 / sigma_sq;  // one division per re-weighting, not per point
    const double* const e2 = error_sq.data();
    const std::size_t outside = indices_above(e2, n, flat_sq, above.data());
    for (std::size_t k = 0; k < outside; ++k) {
      const std::size_t i = above.data()[k];
      if (wt[i] == 0.0) continue;  // a zero prior stays zero
      const double w = wt[i] * options.weight.of_squared(e2[i] * inv_sigma_sq);
      if (w != wt[i]) moved.push_back(i);
      wt[i] = w;
    }
    return sigma_sq;
  };

  // The fit at the current weights: the prior's sums plus (w − prior)·point for the moved points,
  // the rotation refined from the previous fit's. When most points moved, summing afresh is as
  // cheap and keeps the sums from being a difference of large terms.
  auto fit = [&](const Eigen::Matrix3d* warm, double settled_step) {
    if (!svd) return fit_rigid(options.fit, camera, end, weights);
    if (moved.size() > n / 2)
      return fit_rigid_svd(rigid_fit_sums(camera, end, weights), warm, settled_step);
    RigidFitSums sums = prior_sums;
    for (std::size_t i : moved) sums.add(weights[i] - (unit ? 1.0 : prior[i]), camera[i], end[i]);
    return fit_rigid_svd(sums, warm, settled_step);
  };

  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d previous_rotation = Eigen::Matrix3d::Identity();
  for (int it = 1; it <= options.max_iterations; ++it) {
    const RigidFit f =
        fit(it > 1 ? &previous_rotation : nullptr,
            it < options.max_iterations ? kIntermediateSettledStep : kExactSettledStep);
    if (!f.ok) return result;
    result.camera_to_end = f.camera_to_end;
    result.iterations = it;
    // The translation change alone is a lower bound of transform_change: while it is above the
    // tolerance the rotation angle (two 3x3 products and an atan2) need not be computed.
    if (it > 1 &&
        (f.camera_to_end.translation() - previous.translation()).norm() < options.tolerance &&
        transform_change(f.camera_to_end, previous) < options.tolerance) {
      result.converged = true;
      break;
    }
    previous = f.camera_to_end;
    previous_rotation = previous.linear();
    if (it < options.max_iterations) reweight(f.camera_to_end);
  }
  result.scale = std::sqrt(reweight(result.camera_to_end));
  result.weights = std::move(weights);
  result.ok = true;
  return result;
}

}  // namespace handeye
