#include "handeye/core/circle_order.hpp"

#include <Eigen/Eigenvalues>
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

// Normalized DLT: the homography mapping `from` onto `to` (least squares, >= 4 points). With
// x the normalized source point and (yu, yv) the target, the residuals are x·h1 − yu x·h3 and
// x·h2 − yv x·h3 (h1, h2, h3 the rows of H); h1 and h2 are eliminated in closed form
// (h1 = M⁻¹ Bu h3, h2 = M⁻¹ Bv h3 with M = Σ x xᵀ, Bu = Σ yu x xᵀ, Bv = Σ yv x xᵀ), leaving a
// 3 x 3 eigenproblem for h3 (|h3| = 1) instead of the 9 x 9 one of |h| = 1, whose solve was
// most of the ordering's time. Exact correspondences give the same H either way; this fit only
// predicts where the next circle is searched for.
std::optional<Eigen::Matrix3d> fit_homography(const std::vector<Eigen::Vector2d>& from,
                                              const std::vector<Eigen::Vector2d>& to) {
  const std::size_t n = from.size();
  if (n < 4) return std::nullopt;
  // Hartley normalization keeps the normal matrices well conditioned.
  auto normalizer = [n](const std::vector<Eigen::Vector2d>& p) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : p) mean += q;
    mean /= static_cast<double>(n);
    double spread = 0.0;
    for (const auto& q : p) spread += (q - mean).norm();
    spread /= static_cast<double>(n);
    const double s = spread > 0 ? std::sqrt(2.0) / spread : 1.0;
    Eigen::Matrix3d t;
    t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
    return t;
  };
  const Eigen::Matrix3d tf = normalizer(from), tt = normalizer(to);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero(), bu = m, bv = m, c = m;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d x = tf * from[i].homogeneous();
    const Eigen::Vector2d y = (tt * to[i].homogeneous()).hnormalized();
    const Eigen::Matrix3d xx = x * x.transpose();
    m += xx;
    bu += y.x() * xx;
    bv += y.y() * xx;
    c += y.squaredNorm() * xx;
  }
  // Source points on one line leave M singular: no unique homography.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> em(m, Eigen::EigenvaluesOnly);
  if (em.eigenvalues()(0) < 1e-9 * em.eigenvalues()(2)) return std::nullopt;
  const Eigen::LDLT<Eigen::Matrix3d> m_inv(m);
  const Eigen::Matrix3d gu = m_inv.solve(bu), gv = m_inv.solve(bv);
  const Eigen::Matrix3d schur = c - bu * gu - bv * gv;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(0.5 * (schur + schur.transpose()));
  // A unique solution needs a one-dimensional null space.
  if (es.eigenvalues()(1) < 1e-9 * es.eigenvalues()(2)) return std::nullopt;
  const Eigen::Vector3d h3 = es.eigenvectors().col(0);
  Eigen::Matrix3d hn;
  hn.row(0) = (gu * h3).transpose();
  hn.row(1) = (gv * h3).transpose();
  hn.row(2) = h3.transpose();
  const Eigen::Matrix3d out = tt.inverse() * hn * tf;
  if (!out.allFinite() || std::abs(out(2, 2)) < 1e-300) return std::nullopt;
  return Eigen::Matrix3d(out / out(2, 2));
}

// Grows the grid cell by cell from the origin seed; each next centre is predicted by a
// homography (board cell -> image) fitted to the nearby centres assigned so far, so converging
// rows under strong perspective and gently curved rows under lens distortion are followed.
class GridBuilder {
 public:
  GridBuilder(const std::vector<CircleCandidate>& c, const BoardSpec& s)
      : cand_(c), spec_(s), extent_(std::max(s.rows, s.cols) + 1) {}

  // Builds the grid from origin candidate `o`; empty optional and `failure` set when it fails.
  std::optional<std::vector<int>> build(int o, Failure& failure) {
    const double expected_ratio = std::pow(spec_.origin_diameter_mm / spec_.circle_diameter_mm, 2);
    const double small_area = cand_[o].area_px / expected_ratio;
    compatible_.assign(cand_.size(), false);
    // The origin's neighbours (the seed) must be of the size the printed ratio predicts; cells
    // grown later are compared with their own neighbours, as perspective shrinks the far side.
    for (std::size_t j = 0; j < cand_.size(); ++j)
      compatible_[j] = static_cast<int>(j) != o && cand_[j].area_px > 0.4 * small_area &&
                       cand_[j].area_px < 2.5 * small_area;
    origin_ = o;
    small_area_ = small_area;
    used_.assign(cand_.size(), false);
    used_[o] = true;
    const Eigen::Vector2d p0 = cand_[o].center;

    // Step 2: the two nearest neighbours, not on one line through the origin. Under strong
    // perspective a diagonal neighbour can be nearer than a row or column one, so the pairs
    // among the four nearest are tried in order of distance; the first that grows into a
    // complete grid wins (a diagonal basis cannot cover a rectangle).
    std::vector<std::pair<double, int>> near;
    for (std::size_t j = 0; j < cand_.size(); ++j)
      if (compatible_[j]) near.emplace_back((cand_[j].center - p0).norm(), static_cast<int>(j));
    std::sort(near.begin(), near.end());
    if (near.size() > 4) near.resize(4);
    if (near.empty()) {
      failure = {"grid_incomplete", "no circle of the expected size next to the origin circle"};
      return std::nullopt;
    }
    std::vector<std::pair<double, std::pair<int, int>>> pairs;
    for (std::size_t i = 0; i < near.size(); ++i)
      for (std::size_t j = i + 1; j < near.size(); ++j) {
        const Eigen::Vector2d u = (cand_[near[i].second].center - p0).normalized();
        const Eigen::Vector2d v = (cand_[near[j].second].center - p0).normalized();
        if (std::abs(u.dot(v)) > std::cos(35.0 * M_PI / 180.0)) continue;
        if (near[j].first > 3.0 * near[i].first) continue;
        pairs.push_back({near[i].first + near[j].first, {near[i].second, near[j].second}});
      }
    std::sort(pairs.begin(), pairs.end());
    if (pairs.empty()) {
      failure = {"grid_incomplete",
                 "the origin circle has only one neighbour of the expected size; the origin must "
                 "sit at a corner with its row and column in view"};
      return std::nullopt;
    }
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      Failure f;
      auto grid = build_from(o, pairs[i].second.first, pairs[i].second.second, f);
      if (grid) return grid;
      if (i == 0) failure = f;
    }
    return std::nullopt;
  }

 private:
  static constexpr int kUnknown = -1, kEmpty = -2;

  // Grows the grid from the origin `o` and its neighbours `n1`, `n2`.
  std::optional<std::vector<int>> build_from(int o, int n1, int n2, Failure& failure) {
    const Eigen::Vector2d p0 = cand_[o].center;
    // Formula (5): X is the neighbour for which (X − p0) × (Y − p0) > 0 (u right, v down).
    int nx = n1, ny = n2;
    if (cross2(cand_[n1].center - p0, cand_[n2].center - p0) < 0) std::swap(nx, ny);

    used_.assign(cand_.size(), false);
    cell_.assign(extent_ * extent_, kUnknown);
    assign(0, 0, o);
    assign(1, 0, nx);
    assign(0, 1, ny);
    if (!grow(failure)) return std::nullopt;

    // Extent of what was found along X (columns) and Y (rows).
    int count_x = 0, count_y = 0;
    for (int y = 0; y < extent_; ++y)
      for (int x = 0; x < extent_; ++x)
        if (cell_[y * extent_ + x] >= 0) {
          count_x = std::max(count_x, x + 1);
          count_y = std::max(count_y, y + 1);
        }
    if (count_x != spec_.cols || count_y != spec_.rows) {
      if (spec_.rows != spec_.cols && count_x == spec_.rows && count_y == spec_.cols) {
        failure = {"mirrored",
                   fmt("the grid is mirrored: along X (formula 5) there are %.0f circles and along "
                       "Y %.0f, the transpose of the board's %.0f x %.0f; the board is seen from "
                       "behind or its image is flipped",
                       count_x, count_y, spec_.rows, spec_.cols)};
      } else {
        failure = {"grid_mismatch",
                   fmt("from the origin circle the grid spans %.0f circles along the first row "
                       "and %.0f down the first column, expected %.0f and %.0f",
                       count_x, count_y, spec_.cols, spec_.rows) +
                       fmt(" (rows x cols %.0f x %.0f); wrong board spec, or circles hidden or "
                           "outside the image",
                           spec_.rows, spec_.cols)};
      }
      return std::nullopt;
    }
    std::vector<int> grid(spec_.circle_count(), -1);
    for (int r = 0; r < spec_.rows; ++r)
      for (int c = 0; c < spec_.cols; ++c) {
        const int k = cell_[r * extent_ + c];
        if (k < 0) {
          failure = {"grid_incomplete",
                     fmt("no circle found at row %.0f, column %.0f of the grid", r, c)};
          return std::nullopt;
        }
        grid[r * spec_.cols + c] = k;
      }
    return grid;
  }

  void assign(int x, int y, int k) {
    cell_[y * extent_ + x] = k;
    used_[k] = true;
  }

  int at(int x, int y) const {
    if (x < 0 || y < 0 || x >= extent_ || y >= extent_) return kEmpty;
    return cell_[y * extent_ + x];
  }

  // Repeatedly takes the unknown cell with the most assigned 8-neighbours (best constrained
  // prediction; ties to the origin side), predicts its centre and assigns the nearest
  // candidate, or marks it empty.
  bool grow(Failure& failure) {
    for (;;) {
      int best_x = -1, best_y = -1, best_support = 0;
      for (int y = 0; y < extent_; ++y)
        for (int x = 0; x < extent_; ++x) {
          if (at(x, y) != kUnknown) continue;
          int support = 0;
          bool edge = false;  // a 4-neighbour is assigned
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              if ((dx || dy) && at(x + dx, y + dy) >= 0) {
                ++support;
                edge = edge || dx == 0 || dy == 0;
              }
          if (!edge) continue;
          if (support > best_support || (support == best_support && x + y < best_x + best_y)) {
            best_support = support;
            best_x = x;
            best_y = y;
          }
        }
      if (best_x < 0) return true;
      Eigen::Vector2d pred = Eigen::Vector2d::Zero();
      double local = 0.0;
      if (!predict(best_x, best_y, pred, local)) {
        cell_[best_y * extent_ + best_x] = kEmpty;
        continue;
      }
      bool ambiguous = false;
      const int k =
          nearest(pred, kStepTolerance * local, neighbour_area(best_x, best_y), ambiguous);
      if (ambiguous) {
        failure = {"ambiguous_grid",
                   fmt("two circles compete for row %.0f, column %.0f: the rows are not "
                       "separable",
                       best_y, best_x)};
        return false;
      }
      if (k < 0) {
        cell_[best_y * extent_ + best_x] = kEmpty;
      } else {
        assign(best_x, best_y, k);
      }
    }
  }

  // Predicted image centre of cell (x, y) and the local image spacing there.
  bool predict(int x, int y, Eigen::Vector2d& pred, double& local) const {
    // Nearby assigned cells first: a local homography absorbs lens distortion.
    std::vector<Eigen::Vector2d> from, to;
    for (int radius : {2, 3, extent_}) {
      from.clear();
      to.clear();
      for (int yy = std::max(0, y - radius); yy <= std::min(extent_ - 1, y + radius); ++yy)
        for (int xx = std::max(0, x - radius); xx <= std::min(extent_ - 1, x + radius); ++xx)
          if (at(xx, yy) >= 0) {
            from.emplace_back(xx, yy);
            to.push_back(cand_[at(xx, yy)].center);
          }
      if (from.size() >= 6 || radius == extent_) break;
    }
    Eigen::Matrix3d h;
    if (auto fitted = fit_homography(from, to)) {
      h = *fitted;
    } else {
      // Too few or collinear cells (the seed): an affine map from the origin's neighbours.
      const int o = at(0, 0), ex = at(1, 0), ey = at(0, 1);
      if (o < 0 || ex < 0 || ey < 0) return false;
      const Eigen::Vector2d p0 = cand_[o].center;
      h.setIdentity();
      h.block<2, 1>(0, 0) = cand_[ex].center - p0;
      h.block<2, 1>(0, 1) = cand_[ey].center - p0;
      h.block<2, 1>(0, 2) = p0;
    }
    auto map = [&h](double bx, double by) -> Eigen::Vector2d {
      return (h * Eigen::Vector3d(bx, by, 1.0)).hnormalized();
    };
    const Eigen::Vector3d q = h * Eigen::Vector3d(x, y, 1.0);
    if (q.z() <= 1e-12 * q.head<2>().norm()) return false;  // beyond the horizon
    pred = q.hnormalized();
    local = std::numeric_limits<double>::infinity();
    for (const auto& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)}) {
      local = std::min(local, (map(x + d.x(), y + d.y()) - pred).norm());
      local = std::min(local, (map(x - d.x(), y - d.y()) - pred).norm());
    }
    return std::isfinite(local) && local > 0;
  }

  // Nearest unused candidate of about `area` (within a factor 2) within `tol` of `p`;
  // `ambiguous` when a second one is within tol too.
  int nearest(const Eigen::Vector2d& p, double tol, double area, bool& ambiguous) const {
    int best = -1, count = 0;
    double best_d = tol;
    for (std::size_t j = 0; j < cand_.size(); ++j) {
      if (used_[j] || static_cast<int>(j) == origin_) continue;
      const double size = cand_[j].area_px / area;
      if (size < 0.5 || size > 2.0) continue;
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

  // Median area of the assigned 8-neighbours of cell (x, y), the origin counted at the area of
  // a regular circle.
  double neighbour_area(int x, int y) const {
    std::vector<double> areas;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int k = (dx || dy) ? at(x + dx, y + dy) : -1;
        if (k >= 0) areas.push_back(k == origin_ ? small_area_ : cand_[k].area_px);
      }
    return areas.empty() ? small_area_ : median(areas);
  }

  const std::vector<CircleCandidate>& cand_;
  const BoardSpec& spec_;
  int origin_ = -1;
  double small_area_ = 0.0;  // expected area of a regular circle next to the origin
  const int extent_;         // cells considered along each axis: max(rows, cols) + 1
  std::vector<int> cell_;    // candidate of cell (x, y) at y·extent_ + x, or kUnknown/kEmpty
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
