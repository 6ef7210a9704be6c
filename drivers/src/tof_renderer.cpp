#include "handeye/drivers/tof_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "handeye/core/depth_cloud.hpp"
#include "handeye/drivers/device_error.hpp"

namespace handeye::drivers {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr int kTile = 16;
constexpr std::size_t kWiggleTable = 4096;  // a power of two: the index wraps by a mask
constexpr double kInf = std::numeric_limits<double>::infinity();

// Object ids of a hit; the index of the object is added to the base.
enum : int {
  kMiss = 0,
  kBoardFront = 1,
  kBoardSide = 2,
  kPlaneBase = 10,
  kPeachBase = 1000,
  kLeafBase = 2000,
  kBranchBase = 3000
};

const std::array<float, 65536>& normal_table();

// splitmix64: fast, well mixed, one 64-bit state, enough for image noise.
struct Rng {
  std::uint64_t state;
  const float* normals = normal_table().data();  // held: a function-local static checks a guard
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * 0x1.0p-53; }
  double normal();
  // Four independent standard normal draws from one 64-bit number (16 bits each).
  std::array<double, 4> normals4();
};

// Standard normal draws from a table of 2^16 standardized Gaussian samples (exact zero mean, unit
// variance): millions of draws per frame at a table look-up each.
const std::array<float, 65536>& normal_table() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    std::mt19937_64 gen(0x5EED);
    std::normal_distribution<double> n;
    std::vector<double> v(t.size());
    double mean = 0;
    for (double& x : v) mean += (x = n(gen));
    mean /= v.size();
    double var = 0;
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = std::sqrt(var / v.size());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<float>((v[i] - mean) / sd);
    return t;
  }();
  return table;
}

double Rng::normal() {
  return normals[next() >> 48];
}

std::array<double, 4> Rng::normals4() {
  const std::uint64_t x = next();
  const float* t = normals;
  return {t[x & 0xFFFF], t[(x >> 16) & 0xFFFF], t[(x >> 32) & 0xFFFF], t[x >> 48]};
}

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t frame) {
  Rng r{seed ^ (frame * 0xD1B54A32D192ED03ull)};
  r.next();
  return r.next();
}

// Signed distance to an axis-aligned box of half sizes (hx, hy) centred at 0.
double box_sdf(double x, double y, double hx, double hy) {
  const double qx = std::abs(x) - hx, qy = std::abs(y) - hy;
  const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0);
  return std::sqrt(ox * ox + oy * oy) + std::min(std::max(qx, qy), 0.0);
}

// The printed sheet in board coordinates (mm): circles on a grid, a light "×" in each.
class PrintPattern {
 public:
  explicit PrintPattern(const BoardPlacement& b)
      : spec_(b.spec),
        ink_circles_(b.spec.polarity == BoardPolarity::dark_on_light),
        light_(b.light_reflectance),
        dark_(b.dark_reflectance),
        light_bgr_(b.light_bgr),
        dark_bgr_(b.dark_bgr),
        inv_spacing_(1.0 / b.spec.spacing_mm) {
    const double reach = b.spec.origin_diameter_mm / 2 + b.spec.spacing_mm / 2;
    origin_reach2_ = reach * reach;
  }

  // A board point: offset (dx, dy) from its nearest circle of radius r (mm), and whether it
  // shows the circle colour (inside that circle, outside its cross).
  struct Sample {
    double dx, dy, r;
    bool circle;
  };
  Sample sample(double x, double y) const {
    const auto [dx, dy, r] = nearest_circle(x, y);
    return {dx, dy, r, dx * dx + dy * dy <= r * r && !in_cross(dx, dy, r)};
  }
  bool circle_colour(double x, double y) const { return sample(x, y).circle; }

  // False only when no print edge lies within `bound` mm of the sample: the cheap test before
  // edge_distance (square roots), which most board pixels never need.
  bool may_be_near_edge(const Sample& p, double bound) const {
    const double d2 = p.dx * p.dx + p.dy * p.dy;
    const double out = p.r + bound;
    if (d2 > out * out) return false;  // well outside the circle (the cross lies inside it)
    const double in = p.r - bound;
    if (in <= 0 || d2 >= in * in) return true;  // near the rim
    if (!spec_.cross) return false;
    // Well inside: near an arm only within its box grown by the bound.
    const double a = std::abs(p.dx + p.dy) * M_SQRT1_2, b = std::abs(p.dx - p.dy) * M_SQRT1_2;
    const double hl = kArmRatio * p.r + bound, hw = spec_.cross_line_width_mm / 2 + bound;
    return (a <= hl && b <= hw) || (b <= hl && a <= hw);
  }

  // Distance (mm) from the sample to the nearest print edge, an upper bound of it away from edges.
  double edge_distance(const Sample& p) const {
    const double dx = p.dx, dy = p.dy, r = p.r;
    double d = std::abs(std::sqrt(dx * dx + dy * dy) - r);
    if (spec_.cross) {
      // The arms along the diagonals: rotate by 45 degrees.
      const double a = (dx + dy) * M_SQRT1_2, b = (dx - dy) * M_SQRT1_2;
      const double hl = kArmRatio * r, hw = spec_.cross_line_width_mm / 2;
      d = std::min({d, std::abs(box_sdf(a, b, hl, hw)), std::abs(box_sdf(b, a, hl, hw))});
    }
    return d;
  }

  // Share of the parallelogram p + su·bu + sv·bv (su, sv in [-1/2, 1/2]) showing the circle
  // colour, by n x n sub-samples. The footprint is far smaller than the spacing, so one circle
  // (the nearest to p) decides.
  double coverage(const Sample& p, const Vector2d& bu, const Vector2d& bv, int n) const {
    const double dx = p.dx, dy = p.dy, r = p.r;
    const double r2 = r * r;
    int count = 0;
    for (int j = 0; j < n; ++j) {
      const double sv = (j + 0.5) / n - 0.5;
      for (int i = 0; i < n; ++i) {
        const double su = (i + 0.5) / n - 0.5;
        const double x = dx + su * bu.x() + sv * bv.x(), y = dy + su * bu.y() + sv * bv.y();
        count += x * x + y * y <= r2 && !in_cross(x, y, r);
      }
    }
    return double(count) / (n * n);
  }

  double reflectance(bool circle) const { return circle == ink_circles_ ? dark_ : light_; }
  const Vector3d& bgr(bool circle) const { return circle == ink_circles_ ? dark_bgr_ : light_bgr_; }

 private:
  // The cross arms end inside the circle so its outline stays one closed contour.
  static constexpr double kArmRatio = 0.6;

  struct Near {
    double dx, dy, r;
  };
  Near nearest_circle(double x, double y) const {
    const double s = spec_.spacing_mm;
    // Rounding by truncation of a shifted positive value (the board is far smaller than 1e4
    // spacings): std::lround is a library call and this runs for every board pixel.
    const int col =
        std::clamp(static_cast<int>(x * inv_spacing_ + 10000.5) - 10000, 0, spec_.cols - 1);
    const int row =
        std::clamp(static_cast<int>(y * inv_spacing_ + 10000.5) - 10000, 0, spec_.rows - 1);
    Near n{x - col * s, y - row * s, spec_.circle_diameter(row * spec_.cols + col) / 2};
    // The larger origin circle may reach past half a spacing: prefer it when closer to its rim
    // (only tried within half a spacing of that rim, which spares two square roots elsewhere).
    const double r0 = spec_.origin_diameter_mm / 2;
    if (row * spec_.cols + col != 0 && x * x + y * y < origin_reach2_ &&
        std::sqrt(x * x + y * y) - r0 < std::sqrt(n.dx * n.dx + n.dy * n.dy) - n.r)
      n = {x, y, r0};
    return n;
  }
  bool in_cross(double dx, double dy, double r) const {
    if (!spec_.cross) return false;
    const double a = (dx + dy) * M_SQRT1_2, b = (dx - dy) * M_SQRT1_2;
    const double hl = kArmRatio * r, hw = spec_.cross_line_width_mm / 2;
    return (std::abs(a) <= hl && std::abs(b) <= hw) || (std::abs(b) <= hl && std::abs(a) <= hw);
  }

  BoardSpec spec_;
  bool ink_circles_;
  double light_, dark_;
  Vector3d light_bgr_, dark_bgr_;
  double inv_spacing_;
  double origin_reach2_;  // squared distance from the origin centre beyond which it is not tried
};

// A scene object in the camera frame of one render.
struct Bound {
  Vector3d center;
  double radius;
};

struct Hit {
  double t = kInf;  // along the unit-z ray: t is the z of the hit
  int id = kMiss;
  Vector3d normal = Vector3d::Zero();  // unit, camera frame
  Vector2d board = Vector2d::Zero();   // board coordinates of a front-face hit
};

}  // namespace

struct TofRenderer::Impl {
  TofRendererOptions options;
  SimScene scene;
  cv::Mat rays;  // CV_64FC2 undistorted (x/z, y/z) per pixel
  std::optional<PrintPattern> pattern;
  int tiles_x = 0, tiles_y = 0;
  std::vector<Vector3d> tile_axis;  // unit
  std::vector<double> tile_half_angle;
  std::vector<float> ray_norm;       // |(x/z, y/z, 1)| per pixel
  std::vector<double> inv_ray_norm;  // 1 / ray_norm
  std::vector<float> illum;          // illumination(u, v) per pixel
  std::vector<float> wiggle_table;   // sin over one wiggle period

  // The scene in the camera frame of the current render.
  struct View {
    Eigen::Isometry3d base_to_camera;
    // Board: box in board coordinates.
    Eigen::Matrix3d camera_to_board_rotation;
    Vector3d camera_origin_board;
    Vector3d board_front_normal_camera;  // toward a camera in front of the print
    Vector3d board_min, board_max;
    std::vector<Vector3d> plane_normal;  // unit, camera frame
    std::vector<double> plane_offset;
    std::vector<Vector3d> peach_center;
    std::vector<Vector3d> leaf_center, leaf_normal, leaf_major, leaf_minor;
    std::vector<Vector3d> branch_a, branch_b;
    Vector3d light;  // unit, camera frame
    // Per tile: the ids (kBoardFront, kPeachBase + i, ...) whose bounds meet the tile's cone.
    std::vector<std::vector<int>> tile_objects;
  };

  Vector3d ray_at(int u, int v) const {
    const cv::Vec2d r = rays.at<cv::Vec2d>(v, u);
    return {r[0], r[1], 1.0};
  }

  // d ray/du and d ray/dv at a pixel, by central differences of the table.
  std::pair<Vector3d, Vector3d> ray_derivatives(int u, int v) const {
    const int u0 = std::max(u - 1, 0), u1 = std::min(u + 1, options.camera.width - 1);
    const int v0 = std::max(v - 1, 0), v1 = std::min(v + 1, options.camera.height - 1);
    return {(ray_at(u1, v) - ray_at(u0, v)) / double(u1 - u0),
            (ray_at(u, v1) - ray_at(u, v0)) / double(v1 - v0)};
  }

  void build_tiles() {
    const CameraModel& cam = options.camera;
    tiles_x = (cam.width + kTile - 1) / kTile;
    tiles_y = (cam.height + kTile - 1) / kTile;
    tile_axis.resize(tiles_x * tiles_y);
    tile_half_angle.resize(tiles_x * tiles_y);
    for (int ty = 0; ty < tiles_y; ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) {
        // Corners widened by a pixel so sub-samples and neighbours stay inside the cone.
        const double u0 = tx * kTile - 1.5, v0 = ty * kTile - 1.5;
        const double u1 = std::min((tx + 1) * kTile, cam.width) + 0.5;
        const double v1 = std::min((ty + 1) * kTile, cam.height) + 0.5;
        std::vector<Vector3d> corners;
        for (double u : {u0, (u0 + u1) / 2, u1})
          for (double v : {v0, (v0 + v1) / 2, v1})
            corners.push_back(cam.ray(Vector2d(u, v)).normalized());
        Vector3d axis = Vector3d::Zero();
        for (const auto& c : corners) axis += c;
        axis.normalize();
        double angle = 0;
        for (const auto& c : corners)
          angle = std::max(angle, std::acos(std::clamp(axis.dot(c), -1.0, 1.0)));
        tile_axis[ty * tiles_x + tx] = axis;
        tile_half_angle[ty * tiles_x + tx] = angle * 1.05 + 1e-3;
      }
  }

  View make_view(const Eigen::Isometry3d& camera_to_base) const {
    View w;
    w.base_to_camera = camera_to_base.inverse();
    const Eigen::Matrix3d rot = w.base_to_camera.linear();
    std::vector<std::pair<int, Bound>> bounds;
    if (scene.board) {
      const BoardPlacement& b = *scene.board;
      const Eigen::Isometry3d board_to_camera = w.base_to_camera * b.board_to_base;
      w.camera_to_board_rotation = board_to_camera.linear().transpose();
      w.camera_origin_board = board_to_camera.inverse().translation();
      w.board_front_normal_camera = -board_to_camera.linear().col(2);
      const Vector2d lo = b.spec.extent_min(), hi = b.spec.extent_max();
      w.board_min = Vector3d(lo.x(), lo.y(), 0.0);
      w.board_max = Vector3d(hi.x(), hi.y(), b.backing_thickness_mm);
      const Vector3d mid = (w.board_min + w.board_max) / 2;
      bounds.push_back(
          {kBoardFront, {board_to_camera * mid, (w.board_max - w.board_min).norm() / 2 + 1.0}});
    }
    for (const auto& p : scene.planes) {
      const Vector3d n = p.normal.normalized();
      w.plane_normal.push_back(rot * n);
      // n·x = offset in base -> n_c·x_c = offset - n·(camera origin in base)
      w.plane_offset.push_back(p.offset_mm - n.dot(camera_to_base.translation()));
    }
    for (std::size_t i = 0; i < scene.peaches.size(); ++i) {
      w.peach_center.push_back(w.base_to_camera * scene.peaches[i].center_base);
      bounds.push_back({kPeachBase + int(i), {w.peach_center.back(), scene.peaches[i].radius_mm}});
    }
    for (std::size_t i = 0; i < scene.leaves.size(); ++i) {
      const Leaf& l = scene.leaves[i];
      const Vector3d n = l.normal.normalized();
      const Vector3d major = (l.major_axis - l.major_axis.dot(n) * n).normalized();
      w.leaf_center.push_back(w.base_to_camera * l.center_base);
      w.leaf_normal.push_back(rot * n);
      w.leaf_major.push_back(rot * major);
      w.leaf_minor.push_back(rot * n.cross(major));
      bounds.push_back({kLeafBase + int(i), {w.leaf_center.back(), l.semi_major_mm}});
    }
    for (std::size_t i = 0; i < scene.branches.size(); ++i) {
      const Branch& br = scene.branches[i];
      w.branch_a.push_back(w.base_to_camera * br.a_base);
      w.branch_b.push_back(w.base_to_camera * br.b_base);
      bounds.push_back({kBranchBase + int(i),
                        {(w.branch_a.back() + w.branch_b.back()) / 2,
                         (br.b_base - br.a_base).norm() / 2 + br.radius_mm}});
    }
    w.light = rot * scene.light_direction.normalized();
    w.tile_objects.resize(tile_axis.size());
    for (std::size_t t = 0; t < tile_axis.size(); ++t)
      for (const auto& [id, bound] : bounds) {
        const double dist = bound.center.norm();
        if (dist <= bound.radius) {
          w.tile_objects[t].push_back(id);
          continue;
        }
        const double beta = std::acos(std::clamp(tile_axis[t].dot(bound.center) / dist, -1.0, 1.0));
        const double gamma = std::asin(std::min(1.0, bound.radius / dist));
        if (beta <= tile_half_angle[t] + gamma) w.tile_objects[t].push_back(id);
      }
    return w;
  }

  // Nearest intersection of the ray t·d (d = (x, y, 1)) with the planes and `objects`.
  Hit trace(const View& w, const Vector3d& d, const std::vector<int>& objects) const {
    Hit h;
    for (int id : objects) {
      if (id == kBoardFront) {
        trace_board(w, d, h);
      } else if (id >= kBranchBase) {
        trace_branch(w, d, id - kBranchBase, h);
      } else if (id >= kLeafBase) {
        const int i = id - kLeafBase;
        const Leaf& l = scene.leaves[i];
        const double nd = w.leaf_normal[i].dot(d);
        if (std::abs(nd) < 1e-12) continue;
        const double t = w.leaf_normal[i].dot(w.leaf_center[i]) / nd;
        if (!(t > 0 && t < h.t)) continue;
        const Vector3d p = t * d - w.leaf_center[i];
        const double x = p.dot(w.leaf_major[i]) / l.semi_major_mm;
        const double y = p.dot(w.leaf_minor[i]) / l.semi_minor_mm;
        if (x * x + y * y > 1.0) continue;
        h.t = t;
        h.id = id;
        h.normal = nd > 0 ? -w.leaf_normal[i] : w.leaf_normal[i];
      } else if (id >= kPeachBase) {
        const int i = id - kPeachBase;
        const Vector3d& c = w.peach_center[i];
        const double r = scene.peaches[i].radius_mm;
        const double a = d.squaredNorm(), b = d.dot(c), cc = c.squaredNorm() - r * r;
        const double disc = b * b - a * cc;
        if (disc < 0) continue;
        const double t = (b - std::sqrt(disc)) / a;
        if (!(t > 0 && t < h.t)) continue;
        h.t = t;
        h.id = id;
        h.normal = (t * d - c) / r;
      }
    }
    // The background planes last: most pixels see an object in front of them, and the
    // division is only done for a plane nearer than the hit so far (t = offset / nd in (0, h.t)).
    for (std::size_t i = 0; i < w.plane_normal.size(); ++i) {
      const double nd = w.plane_normal[i].dot(d), offset = w.plane_offset[i];
      if (std::abs(nd) < 1e-12 || !(offset * nd > 0) || !(std::abs(offset) < h.t * std::abs(nd)))
        continue;
      const double t = offset / nd;
      if (t > 0 && t < h.t) {
        h.t = t;
        h.id = kPlaneBase + int(i);
        h.normal = nd > 0 ? -w.plane_normal[i] : w.plane_normal[i];
      }
    }
    return h;
  }

  void trace_board(const View& w, const Vector3d& d, Hit& h) const {
    const Vector3d o = w.camera_origin_board;
    const Vector3d db = w.camera_to_board_rotation * d;
    // The usual case first, one division instead of six: the ray enters through the front face
    // (the same t and point as the slab test below).
    if (db.z() > 1e-15 && o.z() < w.board_min.z()) {
      const double t = (w.board_min.z() - o.z()) / db.z();
      const double x = o.x() + t * db.x(), y = o.y() + t * db.y();
      if (x > w.board_min.x() && x < w.board_max.x() && y > w.board_min.y() &&
          y < w.board_max.y()) {
        if (t <= h.t) {
          h.t = t;
          h.id = kBoardFront;
          h.board = Vector2d(x, y);
          h.normal = w.board_front_normal_camera;
        }
        return;
      }
    }
    double t_near = 0.0, t_far = h.t;
    int axis = -1;
    bool from_low = false;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(db[k]) < 1e-15) {
        if (o[k] < w.board_min[k] || o[k] > w.board_max[k]) return;
        continue;
      }
      double t0 = (w.board_min[k] - o[k]) / db[k], t1 = (w.board_max[k] - o[k]) / db[k];
      bool low = true;
      if (t0 > t1) {
        std::swap(t0, t1);
        low = false;
      }
      if (t0 > t_near) {
        t_near = t0;
        axis = k;
        from_low = low;
      }
      t_far = std::min(t_far, t1);
      if (t_near > t_far) return;
    }
    if (axis < 0) return;  // the camera is inside the board
    h.t = t_near;
    if (axis == 2 && from_low) {
      h.id = kBoardFront;
      const Vector3d p = o + t_near * db;
      h.board = Vector2d(p.x(), p.y());
      h.normal = w.board_front_normal_camera;
    } else {
      h.id = kBoardSide;
      Vector3d nb = Vector3d::Zero();
      nb[axis] = from_low ? -1.0 : 1.0;
      h.normal = w.camera_to_board_rotation.transpose() * nb;
    }
  }

  void trace_branch(const View& w, const Vector3d& d, int i, Hit& h) const {
    const double r = scene.branches[i].radius_mm;
    const Vector3d& a = w.branch_a[i];
    const Vector3d ba = w.branch_b[i] - a;
    const double len = ba.norm();
    if (len < 1e-9) return;
    const Vector3d m = ba / len;
    // Cylinder: |(t d - a) - ((t d - a)·m) m| = r.
    const Vector3d dp = d - d.dot(m) * m;
    const Vector3d ap = -a + a.dot(m) * m;
    const double qa = dp.squaredNorm(), qb = dp.dot(ap), qc = ap.squaredNorm() - r * r;
    double best = kInf;
    Vector3d normal = Vector3d::Zero();
    if (qa > 1e-15) {
      const double disc = qb * qb - qa * qc;
      if (disc >= 0) {
        const double t = (-qb - std::sqrt(disc)) / qa;
        const double s = (t * d - a).dot(m);
        if (t > 0 && s >= 0 && s <= len) {
          best = t;
          normal = ((t * d - a) - s * m) / r;
        }
      }
    }
    for (const Vector3d& c : {a, Vector3d(w.branch_b[i])}) {  // hemispherical caps
      const double qa2 = d.squaredNorm(), qb2 = d.dot(c), qc2 = c.squaredNorm() - r * r;
      const double disc = qb2 * qb2 - qa2 * qc2;
      if (disc < 0) continue;
      const double t = (qb2 - std::sqrt(disc)) / qa2;
      if (t > 0 && t < best) {
        best = t;
        normal = (t * d - c) / r;
      }
    }
    if (best < h.t) {
      h.t = best;
      h.id = kBranchBase + i;
      h.normal = normal;
    }
  }

  // Reflectance and visible colour of a hit (the board print at its centre, for the front face).
  void material(const View& w, const Hit& h, double& reflectance, Vector3d& bgr) const {
    if (h.id == kBoardFront) {
      const bool c = pattern->circle_colour(h.board.x(), h.board.y());
      reflectance = pattern->reflectance(c);
      bgr = pattern->bgr(c);
    } else if (h.id == kBoardSide) {
      reflectance = scene.board->light_reflectance * 0.9;
      bgr = Vector3d(210, 212, 215);
    } else if (h.id >= kBranchBase) {
      const Branch& b = scene.branches[h.id - kBranchBase];
      reflectance = b.reflectance;
      bgr = b.bgr;
    } else if (h.id >= kLeafBase) {
      const Leaf& l = scene.leaves[h.id - kLeafBase];
      reflectance = l.reflectance;
      bgr = l.bgr;
    } else if (h.id >= kPeachBase) {
      const Peach& p = scene.peaches[h.id - kPeachBase];
      reflectance = p.reflectance;
      const Vector3d blush = (w.base_to_camera.linear() * p.blush_direction).normalized();
      const double c = std::clamp(0.5 + 0.5 * h.normal.dot(blush), 0.0, 1.0);
      const double f = c * std::sqrt(c);  // c^1.5 without the pow call
      bgr = (1 - f) * p.base_bgr + f * p.blush_bgr;
    } else if (h.id >= kPlaneBase) {
      const BackgroundPlane& p = scene.planes[h.id - kPlaneBase];
      reflectance = p.reflectance;
      bgr = p.bgr;
    } else {
      reflectance = 0;
      bgr = Vector3d::Zero();
    }
  }

  // Uneven illumination of the camera's own light source at pixel (u, v).
  double illumination(int u, int v) const {
    const CameraModel& c = options.camera;
    const double x = (u - c.cx) / (c.width / 2.0), y = (v - c.cy) / (c.height / 2.0);
    const double r2 = (x * x * c.width * c.width + y * y * c.height * c.height) /
                      (double(c.width) * c.width + double(c.height) * c.height);
    const TofNoise& n = options.noise;
    return std::max(0.05, (1.0 - n.vignetting * r2) * (1.0 + n.gradient_x * x + n.gradient_y * y));
  }
};

TofRenderer::TofRenderer(TofRendererOptions options, SimScene scene)
    : impl_(std::make_unique<Impl>()) {
  const CameraModel& c = options.camera;
  auto bad = [](const std::string& m) { throw DeviceError(DeviceErrorCode::invalid_argument, m); };
  if (c.width < 16 || c.height < 16 || c.width > 8192 || c.height > 8192)
    bad("camera.width/height: must be within 16..8192 pixels");
  for (double v : {c.fx, c.fy})
    if (!(std::isfinite(v) && v > 0)) bad("camera.fx/fy: must be positive numbers");
  for (double v : {c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3})
    if (!std::isfinite(v)) bad("camera.cx/cy/k1/k2/p1/p2/k3: must be finite numbers");
  if (!(options.min_range_mm >= 0 && options.max_range_mm > options.min_range_mm &&
        options.max_range_mm <= 65535))
    bad("min_range_mm/max_range_mm: need 0 <= min < max <= 65535");
  if (options.pattern_supersampling < 1 || options.pattern_supersampling > 16)
    bad("pattern_supersampling: must be within 1..16");
  if (options.silhouette_supersampling < 1 || options.silhouette_supersampling > 8)
    bad("silhouette_supersampling: must be within 1..8");
  const TofNoise& n = options.noise;
  for (double v :
       {n.sigma_a_mm, n.sigma_b_mm_per_m2, n.amplitude_sigma, n.amplitude_shot, n.color_sigma,
        n.gross_min_mm, n.gross_max_mm, n.min_return, n.flying_pixel_min_jump_mm})
    if (!(std::isfinite(v) && v >= 0)) bad("noise: sigmas, magnitudes and thresholds must be >= 0");
  for (double p : {n.invalid_probability, n.flying_pixel_probability, n.edge_invalid_probability,
                   n.gross_error_probability})
    if (!(p >= 0 && p <= 1)) bad("noise: probabilities must be within [0, 1]");
  if (n.flying_pixel_probability + n.edge_invalid_probability > 1)
    bad("noise: flying_pixel_probability + edge_invalid_probability must not exceed 1");
  if (!(n.rho_ref > 0 && n.rho_floor > 0)) bad("noise.rho_ref/rho_floor: must be positive");
  if (!std::isfinite(n.amplitude_bias_mm)) bad("noise.amplitude_bias_mm: must be finite");
  if (!std::isfinite(n.wiggle_amplitude_mm)) bad("noise.wiggle_amplitude_mm: must be finite");
  if (!(n.wiggle_period_mm > 0)) bad("noise.wiggle_period_mm: must be positive");
  if (scene.board) {
    const auto errors = scene.board->spec.validate();
    if (!errors.empty()) bad("scene.board.spec." + errors.front());
    if (!(scene.board->backing_thickness_mm > 0))
      bad("scene.board.backing_thickness_mm: must be positive");
  }
  for (const Peach& p : scene.peaches)
    if (!(p.radius_mm > 0 && p.center_base.allFinite()))
      bad("scene.peaches: radius must be positive and the centre finite");
  for (const Leaf& l : scene.leaves)
    if (!(l.semi_major_mm > 0 && l.semi_minor_mm > 0) || l.normal.norm() < 1e-9 ||
        l.normal.normalized().cross(l.major_axis).norm() < 1e-9)
      bad("scene.leaves: semi-axes must be positive, normal and major_axis non-parallel");
  for (const Branch& b : scene.branches)
    if (!(b.radius_mm > 0) || (b.b_base - b.a_base).norm() < 1e-6)
      bad("scene.branches: radius must be positive and the ends distinct");
  for (const BackgroundPlane& p : scene.planes)
    if (p.normal.norm() < 1e-9) bad("scene.planes: normal must be non-zero");

  impl_->options = std::move(options);
  impl_->scene = std::move(scene);
  impl_->rays = ray_table(impl_->options.camera);
  if (impl_->scene.board) impl_->pattern.emplace(*impl_->scene.board);
  impl_->build_tiles();
  Impl& m = *impl_;
  const int w = m.options.camera.width, h = m.options.camera.height;
  m.ray_norm.resize(static_cast<std::size_t>(w) * h);
  m.illum.resize(m.ray_norm.size());
  m.inv_ray_norm.resize(m.ray_norm.size());
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      m.ray_norm[v * w + u] = static_cast<float>(m.ray_at(u, v).norm());
      m.inv_ray_norm[v * w + u] = 1.0 / m.ray_norm[v * w + u];
      m.illum[v * w + u] = static_cast<float>(m.illumination(u, v));
    }
  m.wiggle_table.resize(kWiggleTable);
  for (std::size_t i = 0; i < m.wiggle_table.size(); ++i)
    m.wiggle_table[i] = static_cast<float>(std::sin(2 * M_PI * (i + 0.5) / m.wiggle_table.size()));
  normal_table();
}

TofRenderer::~TofRenderer() = default;
TofRenderer::TofRenderer(TofRenderer&&) noexcept = default;
TofRenderer& TofRenderer::operator=(TofRenderer&&) noexcept = default;

const TofRendererOptions& TofRenderer::options() const {
  return impl_->options;
}
const SimScene& TofRenderer::scene() const {
  return impl_->scene;
}

Frame TofRenderer::render(const Eigen::Isometry3d& camera_to_base,
                          std::uint64_t frame_number) const {
  const Impl& m = *impl_;
  const TofRendererOptions& opt = m.options;
  const TofNoise& noise = opt.noise;
  const CameraModel& cam = opt.camera;
  const int width = cam.width, height = cam.height;
  const Impl::View view = m.make_view(camera_to_base);
  Rng rng{mix_seed(noise.seed, frame_number)};

  // The centre ray of every pixel, traced one row ahead of the shading so the silhouette test
  // can look at the rows above and below (three rows live at a time).
  std::array<std::vector<Hit>, 3> rows;
  for (auto& r : rows) r.resize(width);
  auto trace_row = [&](int v) {
    std::vector<Hit>& out = rows[v % 3];
    for (int u = 0; u < width; ++u) {
      const auto& objects = view.tile_objects[(v / kTile) * m.tiles_x + u / kTile];
      out[u] = m.trace(view, m.ray_at(u, v), objects);
    }
  };
  trace_row(0);
  const bool unit_falloff = opt.amplitude_falloff_exponent == 1.0;

  Frame frame;
  frame.camera = cam;
  frame.intensity.create(height, width, CV_8UC1);
  frame.depth.create(height, width, CV_16UC1);
  if (opt.render_color) frame.color.create(height, width, CV_8UC3);

  const int ns = opt.pattern_supersampling, nsil = opt.silhouette_supersampling;
  const double amp_scale = 255.0 * opt.amplitude_gain;
  const double ref_mm = opt.amplitude_reference_distance_mm;
  const double ambient = m.scene.ambient;
  const double f_min = std::min(cam.fx, cam.fy);
  // Lambert shading of the flat board front, one value per render.
  const double board_shading =
      m.pattern
          ? ambient + (1 - ambient) * std::max(0.0, view.board_front_normal_camera.dot(view.light))
          : 0.0;

  const double falloff_exponent = opt.amplitude_falloff_exponent;
  const double amp_sigma = noise.amplitude_sigma, amp_shot = noise.amplitude_shot;
  const bool amp_noise = amp_sigma > 0 || amp_shot > 0;
  const double color_sigma = noise.color_sigma;
  const double flying_p = noise.flying_pixel_probability;
  const double flying_or_dropped_p = flying_p + noise.edge_invalid_probability;
  const double min_return = noise.min_return, invalid_p = noise.invalid_probability;
  const double sigma_a = noise.sigma_a_mm, sigma_b = noise.sigma_b_mm_per_m2;
  const double rho_ref = noise.rho_ref, rho_floor = noise.rho_floor, inv_rho_ref = 1.0 / rho_ref;
  const double bias_mm = noise.amplitude_bias_mm;
  const double wiggle_amp = noise.wiggle_amplitude_mm;
  const double inv_wiggle_period = 1.0 / noise.wiggle_period_mm;
  const float* const wiggle_table = m.wiggle_table.data();
  const double gross_p = noise.gross_error_probability;
  const double gross_min = noise.gross_min_mm, gross_max = noise.gross_max_mm;
  const double min_range = opt.min_range_mm, max_range = opt.max_range_mm;

  // One row of shaded pixels between the geometry and the noise loops.
  struct Shaded {
    bool hit, mixed;
    double rho_lit, range, mixed_range;
    Vector3d bgr;
  };
  std::vector<Shaded> shaded(width);
  for (int v = 0; v < height; ++v) {
    if (v + 1 < height) trace_row(v + 1);
    const std::vector<Hit>& row = rows[v % 3];
    auto* out_i = frame.intensity.ptr<std::uint8_t>(v);
    auto* out_d = frame.depth.ptr<std::uint16_t>(v);
    auto* out_c = opt.render_color ? frame.color.ptr<cv::Vec3b>(v) : nullptr;
    const double* const inv_ray_norm = m.inv_ray_norm.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      const Hit& h = row[u];
      const Vector3d d = m.ray_at(u, v);
      const double dnorm = m.ray_norm[v * width + u];
      const double inv_dnorm = inv_ray_norm[u];
      Shaded& out = shaded[u];
      out.hit = h.id != kMiss;
      if (!out.hit) continue;
      // A silhouette: a 4-neighbour shows another object.
      bool silhouette = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= width || vv >= height) continue;
        const int other = rows[vv % 3][uu].id;
        if (other != h.id) silhouette = true;
      }

      double rho = 0, range = h.t * dnorm;  // rho: reflectance · cos(incidence), area mean
      Vector3d bgr = Vector3d::Zero();
      bool mixed_depth = false;
      double mixed_range = range;
      const double illum = m.illum[v * width + u];

      // inv_norm = 1 / |ray|: the divider and square-root unit is what limits this loop.
      auto shade = [&](const Hit& hit, const Vector3d& ray, double inv_norm, double& refl_cos,
                       Vector3d& colour) {
        double refl;
        m.material(view, hit, refl, colour);
        const double cosi = std::abs(hit.normal.dot(ray)) * inv_norm;
        refl_cos = refl * cosi;
        colour *= ambient + (1 - ambient) * std::max(0.0, hit.normal.dot(view.light));
      };

      if (silhouette && nsil > 1) {
        const auto [ddu, ddv] = m.ray_derivatives(u, v);
        double weight = 0, range_min = kInf, range_max = 0, range_sum = 0;
        for (int j = 0; j < nsil; ++j)
          for (int i = 0; i < nsil; ++i) {
            const double su = (i + 0.5) / nsil - 0.5, sv = (j + 0.5) / nsil - 0.5;
            const Vector3d ray = d + su * ddu + sv * ddv;
            const auto& objects = view.tile_objects[(v / kTile) * m.tiles_x + u / kTile];
            const Hit sub = m.trace(view, ray, objects);
            if (sub.id == kMiss) continue;
            double rc;
            Vector3d colour;
            const double ray_norm_sub = ray.norm();
            shade(sub, ray, 1.0 / ray_norm_sub, rc, colour);
            rho += rc;
            bgr += colour;
            const double r = sub.t * ray_norm_sub;
            range_min = std::min(range_min, r);
            range_max = std::max(range_max, r);
            // A TOF pixel integrates the returned light: its range is the amplitude-weighted
            // mean of what it sees (falling off with range squared).
            const double wgt = rc / (r * r);
            range_sum += wgt * r;
            weight += wgt;
          }
        rho /= nsil * nsil;
        bgr /= nsil * nsil;
        if (range_max - range_min > noise.flying_pixel_min_jump_mm && weight > 0) {
          mixed_depth = true;
          mixed_range = range_sum / weight;
        }
      } else if (h.id == kBoardFront && m.pattern) {
        // The print: material() of the front face, with the pattern sample kept for the edge test.
        const PrintPattern::Sample print = m.pattern->sample(h.board.x(), h.board.y());
        const Vector3d& n = view.board_front_normal_camera;
        const double nd = n.dot(d);
        const double cosi = std::abs(nd) * inv_dnorm;
        rho = m.pattern->reflectance(print.circle) * cosi;
        bgr = board_shading * m.pattern->bgr(print.circle);
        // A pixel spans at most ~range / (f · cos) mm of the board: only near a print edge
        // is its footprint worth computing.
        if (ns > 1) {
          const double footprint_bound = 2.0 * h.t * dnorm / (f_min * std::max(cosi, 0.05));
          if (m.pattern->may_be_near_edge(print, footprint_bound)) {
            const double edge = m.pattern->edge_distance(print);
            if (edge < footprint_bound) {
              // The pixel's footprint on the board: the board coordinates' derivatives.
              const auto [ddu, ddv] = m.ray_derivatives(u, v);
              const Eigen::Matrix3d& rcb = view.camera_to_board_rotation;
              const Vector3d dp_du = h.t * (ddu - d * (n.dot(ddu) / nd));
              const Vector3d dp_dv = h.t * (ddv - d * (n.dot(ddv) / nd));
              const Vector2d bu = (rcb * dp_du).head<2>();
              const Vector2d bv = (rcb * dp_dv).head<2>();
              const double footprint = 0.75 * (bu.norm() + bv.norm());
              if (edge < footprint) {
                // Area coverage of the print by n x n sub-samples over the pixel square.
                const double f = m.pattern->coverage(print, bu, bv, ns);
                rho = cosi *
                      (f * m.pattern->reflectance(true) + (1 - f) * m.pattern->reflectance(false));
                bgr = board_shading * (f * m.pattern->bgr(true) + (1 - f) * m.pattern->bgr(false));
              }
            }
          }
        }
      } else {
        shade(h, d, inv_dnorm, rho, bgr);
      }
      out.rho_lit = rho * illum;
      out.range = range;
      out.mixed = mixed_depth;
      out.mixed_range = mixed_range;
      out.bgr = bgr;
    }

    // Noise, in a second loop over the row (same draw order as one pass): its parameters are
    // locals, since the 8-bit stores may alias anything and would force members to be reloaded.
    for (int u = 0; u < width; ++u) {
      const Shaded& s = shaded[u];
      if (!s.hit) {
        out_i[u] = 0;
        out_d[u] = 0;
        if (out_c) out_c[u] = cv::Vec3b(0, 0, 0);
        continue;
      }
      const double rho_lit = s.rho_lit, range = s.range;
      const double inv_range = 1.0 / range;
      const std::array<double, 4> g = rng.normals4();  // amplitude, colour (3)
      // Amplitude image.
      double amp =
          amp_scale * rho_lit *
          (unit_falloff ? ref_mm * inv_range : std::pow(ref_mm * inv_range, falloff_exponent));
      if (amp_noise) amp += (amp_sigma + amp_shot * std::sqrt(std::max(amp, 0.0))) * g[0];
      out_i[u] = cv::saturate_cast<std::uint8_t>(amp);

      if (out_c) {
        const double c0 = s.bgr[0] + color_sigma * g[1], c1 = s.bgr[1] + color_sigma * g[2],
                     c2 = s.bgr[2] + color_sigma * g[3];
        out_c[u] =
            cv::Vec3b(cv::saturate_cast<std::uint8_t>(c0), cv::saturate_cast<std::uint8_t>(c1),
                      cv::saturate_cast<std::uint8_t>(c2));
      }

      // Depth: range error along the ray, then z, then whole millimetres.
      bool valid = true;
      double r = range;
      if (s.mixed) {
        const double p = rng.uniform();
        if (p < flying_p)
          r = s.mixed_range;
        else if (p < flying_or_dropped_p)
          valid = false;
      }
      // The divider is the bottleneck of this loop: reciprocals are computed once.
      const double dm = r * 1e-3, q = s.mixed ? 500.0 / r : 500.0 * inv_range;
      if (min_return > 0 && rho_lit * q * q < min_return) valid = false;
      if (invalid_p > 0 && rng.uniform() < invalid_p) valid = false;
      const double sigma =
          (sigma_a + sigma_b * dm * dm) * std::sqrt(rho_ref / std::max(rho_lit, rho_floor));
      const double bias = bias_mm * (1.0 - std::min(rho_lit, rho_ref) * inv_rho_ref);
      if (sigma > 0) r += sigma * rng.normal();
      r += bias;
      if (wiggle_amp != 0) {
        // range > 0: truncation is floor.
        const double x = range * inv_wiggle_period;
        const double phase = x - static_cast<double>(static_cast<std::int64_t>(x));
        r += wiggle_amp *
             wiggle_table[static_cast<std::size_t>(phase * kWiggleTable) & (kWiggleTable - 1)];
      }
      if (gross_p > 0 && rng.uniform() < gross_p) {
        const double mag = gross_min + (gross_max - gross_min) * rng.uniform();
        r += rng.uniform() < 0.5 ? -mag : mag;
      }
      if (r < min_range || r > max_range) valid = false;
      const double z = r * inv_ray_norm[u] + 0.5;  // whole millimetres (z > 0: truncation rounds)
      out_d[u] = valid && z >= 1 && z < 65536 ? static_cast<std::uint16_t>(z) : 0;
    }
  }
  frame.cloud = organized_cloud_from_depth(frame.depth, m.rays);
  return frame;
}

std::vector<Eigen::Vector3d> true_circle_centers_camera(const BoardPlacement& board,
                                                        const Eigen::Isometry3d& camera_to_base) {
  const Eigen::Isometry3d base_to_camera = camera_to_base.inverse();
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < board.spec.circle_count(); ++k)
    out.push_back(base_to_camera * board.circle_center_base(k));
  return out;
}

std::vector<std::optional<Eigen::Vector2d>> true_circle_centers_pixel(
    const BoardPlacement& board, const CameraModel& camera,
    const Eigen::Isometry3d& camera_to_base) {
  std::vector<std::optional<Eigen::Vector2d>> out;
  for (const auto& p : true_circle_centers_camera(board, camera_to_base))
    out.push_back(camera.project(p));
  return out;
}

}  // namespace handeye::drivers
