#include "handeye/core/circle_order.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <optional>

namespace handeye {
namespace {

constexpr double kStepTolerance = 0.3;      // of the local spacing, for a predicted centre
constexpr double kResidualTolerance = 0.3;  // of the spacing, for the final homography check

std::string fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Failure {
  std::string code, message;
};

class GridBuilder {
 public:
  GridBuilder(const std::vector<CircleCandidate>& c, const BoardSpec& s) : cand_(c), spec_(s) {}

  // Builds the grid from origin candidate `o`; empty optional and `failure` set when it fails.
  std::optional<std::vector<int>> build(int o, Failure& failure) {
    const double expected_ratio = std::pow(spec_.origin_diameter_mm / spec_.circle_diameter_mm, 2);
    const double small_area = cand_[o].area_px / expected_ratio;
    compatible_.assign(cand_.size(), false);
    for (std::size_t j = 0; j < cand_.size(); ++j)
      compatible_[j] = static_cast<int>(j) != o && cand_[j].area_px > 0.4 * small_area &&
                       cand_[j].area_px < 2.5 * small_area;
    used_.assign(cand_.size(), false);
    used_[o] = true;
    const Eigen::Vector2d p0 = cand_[o].center;

    // Step 2: the two nearest neighbours, not on one line through the origin.
    int n1 = -1, n2 = -1;
    double d1 = 1e300;
    for (std::size_t j = 0; j < cand_.size(); ++j)
      if (compatible_[j] && (cand_[j].center - p0).norm() < d1) {
        d1 = (cand_[j].center - p0).norm();
        n1 = static_cast<int>(j);
      }
    if (n1 < 0) {
      failure = {"grid_incomplete", "no circle of the expected size next to the origin circle"};
      return std::nullopt;
    }
    const Eigen::Vector2d a = (cand_[n1].center - p0).normalized();
    double d2 = 1e300;
    for (std::size_t j = 0; j < cand_.size(); ++j) {
      if (!compatible_[j] || static_cast<int>(j) == n1) continue;
      const Eigen::Vector2d v = cand_[j].center - p0;
      if (std::abs(a.dot(v.normalized())) > std::cos(35.0 * M_PI / 180.0)) continue;
      if (v.norm() < d2) {
        d2 = v.norm();
        n2 = static_cast<int>(j);
      }
    }
    if (n2 < 0 || d2 > 3.0 * d1) {
      failure = {"grid_incomplete",
                 "the origin circle has only one neighbour of the expected size; the origin must "
                 "sit at a corner with its row and column in view"};
      return std::nullopt;
    }
    // Formula (5): X is the neighbour for which (X − p0) × (Y − p0) > 0 (u right, v down).
    int nx = n1, ny = n2;
    if (cross2(cand_[n1].center - p0, cand_[n2].center - p0) < 0) std::swap(nx, ny);

    std::vector<int> row0 = walk(o, nx), col0 = walk(o, ny);
    const int count_x = static_cast<int>(row0.size()), count_y = static_cast<int>(col0.size());
    if (count_x != spec_.cols || count_y != spec_.rows) {
      if (spec_.rows != spec_.cols && count_x == spec_.rows && count_y == spec_.cols) {
        failure = {"mirrored",
                   fmt("the grid is mirrored: along X (formula 5) there are %.0f circles and along "
                       "Y %.0f, the transpose of the board's %.0f x %.0f; the board is seen from "
                       "behind or its image is flipped",
                       count_x, count_y, spec_.rows, spec_.cols)};
      } else {
        failure = {"grid_mismatch",
                   fmt("from the origin circle %.0f circles were found along the first row and "
                       "%.0f down the first column, expected %.0f and %.0f (rows x cols %.0f x ",
                       count_x, count_y, spec_.cols, spec_.rows) +
                       fmt("%.0f); wrong board spec, or circles hidden or outside the image",
                           spec_.rows, spec_.cols)};
      }
      return std::nullopt;
    }
    std::vector<int> grid(spec_.circle_count(), -1);
    for (int c = 0; c < spec_.cols; ++c) grid[c] = row0[c];
    for (int r = 0; r < spec_.rows; ++r) grid[r * spec_.cols] = col0[r];
    for (int r = 1; r < spec_.rows; ++r)
      for (int c = 1; c < spec_.cols; ++c) {
        const Eigen::Vector2d left = cand_[grid[r * spec_.cols + c - 1]].center;
        const Eigen::Vector2d up = cand_[grid[(r - 1) * spec_.cols + c]].center;
        const Eigen::Vector2d diag = cand_[grid[(r - 1) * spec_.cols + c - 1]].center;
        const double local = std::min((left - diag).norm(), (up - diag).norm());
        bool ambiguous = false;
        int k = nearest(left + up - diag, kStepTolerance * local, ambiguous);
        if (k < 0 && !ambiguous) {
          // Strong perspective bends the parallelogram: predict from a homography of every
          // centre assigned so far instead.
          std::vector<cv::Point2d> b, im;
          for (int i = 0; i < spec_.circle_count(); ++i)
            if (grid[i] >= 0) {
              b.emplace_back(i % spec_.cols, i / spec_.cols);
              im.emplace_back(cand_[grid[i]].center.x(), cand_[grid[i]].center.y());
            }
          const cv::Mat h = b.size() >= 4 ? cv::findHomography(b, im, 0) : cv::Mat();
          if (!h.empty()) {
            const cv::Mat q = h * (cv::Mat_<double>(3, 1) << c, r, 1.0);
            const Eigen::Vector2d pred(q.at<double>(0) / q.at<double>(2),
                                       q.at<double>(1) / q.at<double>(2));
            const double wide = std::max((left - diag).norm(), (up - diag).norm());
            k = nearest(pred, kStepTolerance * wide, ambiguous);
          }
        }
        if (ambiguous) {
          failure = {"ambiguous_grid",
                     fmt("two circles compete for row %.0f, column %.0f: the rows are not "
                         "separable",
                         r, c)};
          return std::nullopt;
        }
        if (k < 0) {
          failure = {"grid_incomplete",
                     fmt("no circle found at row %.0f, column %.0f of the grid", r, c)};
          return std::nullopt;
        }
        used_[k] = true;
        grid[r * spec_.cols + c] = k;
      }
    return grid;
  }

 private:
  // Nearest unused compatible candidate within `tol` of `p`; `ambiguous` when a second one is
  // within tol too.
  int nearest(const Eigen::Vector2d& p, double tol, bool& ambiguous) const {
    int best = -1, count = 0;
    double best_d = tol;
    for (std::size_t j = 0; j < cand_.size(); ++j) {
      if (!compatible_[j] || used_[j]) continue;
      const double d = (cand_[j].center - p).norm();
      if (d < tol) ++count;
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    ambiguous = count > 1;
    return best;
  }

  // Walks from `start` through `next` on, predicting each centre from the last step.
  std::vector<int> walk(int start, int next) {
    std::vector<int> line = {start, next};
    used_[next] = true;
    const int limit = std::max(spec_.rows, spec_.cols) + 1;
    while (static_cast<int>(line.size()) <= limit) {
      const Eigen::Vector2d last = cand_[line.back()].center;
      const Eigen::Vector2d step = last - cand_[line[line.size() - 2]].center;
      bool ambiguous = false;
      const int k = nearest(last + step, kStepTolerance * step.norm(), ambiguous);
      if (k < 0 || ambiguous) break;
      const double size = cand_[k].area_px / cand_[line.back()].area_px;
      if (line.size() > 2 && (size < 0.55 || size > 1.8)) break;
      used_[k] = true;
      line.push_back(k);
    }
    return line;
  }

  const std::vector<CircleCandidate>& cand_;
  const BoardSpec& spec_;
  std::vector<bool> compatible_, used_;
};

// Area of each candidate over the median of its three nearest not-much-smaller neighbours.
std::vector<double> largeness(const std::vector<CircleCandidate>& c, double expected_ratio) {
  std::vector<double> out(c.size(), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    std::vector<std::pair<double, double>> near;  // distance, area
    for (std::size_t j = 0; j < c.size(); ++j)
      if (j != i && c[j].area_px >= c[i].area_px / (3.0 * expected_ratio))
        near.emplace_back((c[j].center - c[i].center).norm(), c[j].area_px);
    if (near.size() < 2) continue;
    std::sort(near.begin(), near.end());
    std::vector<double> areas;
    for (std::size_t k = 0; k < std::min<std::size_t>(3, near.size()); ++k)
      areas.push_back(near[k].second);
    out[i] = c[i].area_px / median(areas);
  }
  return out;
}

}  // namespace

OrderResult order_circles(const std::vector<CircleCandidate>& cand, const BoardSpec& spec) {
  OrderResult result;
  const int n = spec.circle_count();
  if (static_cast<int>(cand.size()) < n) {
    result.error_code = "too_few_circles";
    result.error = fmt("%.0f circle-like blobs found, the board has %.0f (%.0f x ", cand.size(), n,
                       spec.rows) +
                   fmt("%.0f)", spec.cols);
    return result;
  }
  const double expected_ratio = std::pow(spec.origin_diameter_mm / spec.circle_diameter_mm, 2);
  // The origin must be clearly larger than its neighbours: at least the geometric mean of 1
  // and the printed area ratio.
  const double threshold = std::sqrt(expected_ratio);
  const std::vector<double> ratio = largeness(cand, expected_ratio);
  std::vector<int> origins;
  for (std::size_t i = 0; i < cand.size(); ++i)
    if (ratio[i] >= threshold) origins.push_back(static_cast<int>(i));
  std::sort(origins.begin(), origins.end(), [&](int a, int b) { return ratio[a] > ratio[b]; });
  if (origins.empty()) {
    const double best = ratio.empty() ? 0.0 : *std::max_element(ratio.begin(), ratio.end());
    result.error_code = "origin_not_found";
    result.error =
        fmt("no circle is clearly larger than its neighbours (largest area ratio %.2f, "
            "need %.2f; the printed origin is %.2f times the area of a circle)",
            best, threshold, expected_ratio);
    return result;
  }

  GridBuilder builder(cand, spec);
  std::vector<std::vector<int>> grids;
  Failure first_failure;
  for (int o : origins) {
    Failure f;
    if (auto g = builder.build(o, f)) {
      grids.push_back(*g);
    } else if (first_failure.code.empty()) {
      first_failure = f;
    }
  }
  if (grids.empty()) {
    result.error_code = first_failure.code;
    result.error = first_failure.message;
    return result;
  }
  if (grids.size() > 1) {
    result.error_code = "ambiguous_origin";
    result.error =
        fmt("%.0f circles could each be the origin of a complete grid; the origin "
            "circle is not clearly the largest",
            grids.size());
    return result;
  }
  const std::vector<int>& g = grids.front();
  OrderedCircles& out = result.grid;
  for (int k : g) out.circles.push_back(cand[k]);

  // Formula (5) with the centroid: the grid must lie between the X and Y directions.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& c : out.circles) centroid += c.center;
  centroid /= n;
  const Eigen::Vector2d p0 = out.circles[0].center;
  const Eigen::Vector2d vx = out.circles[1].center - p0, vy = out.circles[spec.cols].center - p0;
  const Eigen::Vector2d vc = centroid - p0;
  if (!(cross2(vx, vc) > 0 && cross2(vc, vy) > 0 && cross2(vx, vy) > 0)) {
    result.error_code = "order_inconsistent";
    result.error =
        "the centroid of the circles does not lie between the X and Y directions "
        "from the origin; the origin circle is not at a corner of the grid";
    return result;
  }

  std::vector<double> spacings;
  for (int r = 0; r < spec.rows; ++r)
    for (int c = 0; c < spec.cols; ++c) {
      const int k = r * spec.cols + c;
      if (c + 1 < spec.cols)
        spacings.push_back((out.circles[k + 1].center - out.circles[k].center).norm());
      if (r + 1 < spec.rows)
        spacings.push_back((out.circles[k + spec.cols].center - out.circles[k].center).norm());
    }
  out.spacing_px = median(spacings);

  std::vector<cv::Point2d> board, image;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d b = spec.circle_center(k);
    board.emplace_back(b.x(), b.y());
    image.emplace_back(out.circles[k].center.x(), out.circles[k].center.y());
  }
  const cv::Mat h = cv::findHomography(board, image, 0);
  if (h.empty()) {
    result.error_code = "order_inconsistent";
    result.error = "no homography fits the ordered circle centres";
    return result;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.board_to_image(r, c) = h.at<double>(r, c);
  int worst = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d q = out.board_to_image * Eigen::Vector3d(board[k].x, board[k].y, 1.0);
    const double e = (q.hnormalized() - out.circles[k].center).norm();
    if (e > out.max_residual_px) {
      out.max_residual_px = e;
      worst = k;
    }
  }
  if (out.max_residual_px > kResidualTolerance * out.spacing_px) {
    result.error_code = "order_inconsistent";
    result.error =
        fmt("the ordered centres do not form one plane grid: circle %.0f is %.1f px off "
            "the board homography (limit %.1f px)",
            worst, out.max_residual_px, kResidualTolerance * out.spacing_px);
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace handeye
