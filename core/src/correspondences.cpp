#include "handeye/core/correspondences.hpp"

#include <algorithm>
#include <utility>

#include "handeye/core/avx2_clone.hpp"

namespace handeye {

Correspondences build_correspondences(const HandEyeProblem& problem) {
  return build_correspondences(problem, TouchPointLookup(problem.touch_points));
}

Correspondences build_correspondences(const HandEyeProblem& problem,
                                      const TouchPointLookup& touched) {
  return build_correspondences(problem, touched, problem.format, 1.0, 1.0);
}

namespace {

// Indices up to this go into the direct table (4 bytes each); a board has a few hundred circles.
constexpr int kMaxDirectIndex = 1 << 12;

}  // namespace

TouchPointLookup::TouchPointLookup(const std::vector<TouchPoint>& touch_points) {
  int largest = -1;
  for (const TouchPoint& t : touch_points) {
    if (t.index < 0 || t.index > kMaxDirectIndex) direct_ = false;
    largest = std::max(largest, t.index);
  }
  if (direct_) {
    table_.assign(static_cast<std::size_t>(largest + 1), -1);
    for (std::size_t k = touch_points.size(); k-- > 0;)  // backwards: the first position wins
      table_[static_cast<std::size_t>(touch_points[k].index)] = static_cast<int>(k);
    return;
  }
  // (index, position) pairs flattened and sorted by index, then position.
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(touch_points.size());
  for (std::size_t k = 0; k < touch_points.size(); ++k)
    pairs.emplace_back(touch_points[k].index, static_cast<int>(k));
  std::sort(pairs.begin(), pairs.end());
  table_.reserve(2 * pairs.size());
  for (const auto& [index, position] : pairs) {
    table_.push_back(index);
    table_.push_back(position);
  }
}

int TouchPointLookup::find_sorted(int index) const {
  std::size_t lo = 0, hi = table_.size() / 2;  // first pair with pair.index >= index
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (table_[2 * mid] < index)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < table_.size() / 2 && table_[2 * lo] == index ? table_[2 * lo + 1] : -1;
}

Correspondences build_correspondences(const HandEyeProblem& problem, const PoseFormat& format,
                                      double camera_scale, double robot_scale) {
  return build_correspondences(problem, TouchPointLookup(problem.touch_points), format,
                               camera_scale, robot_scale);
}

HANDEYE_AVX2_CLONE Correspondences build_correspondences(const HandEyeProblem& problem,
                                                         const TouchPointLookup& lookup,
                                                         const PoseFormat& format,
                                                         double camera_scale, double robot_scale) {
  const double mm = millimetres_per(problem.format.units.length);
  Correspondences c;
  c.touch_base.reserve(problem.touch_points.size());
  c.touch_index.reserve(problem.touch_points.size());
  for (const TouchPoint& t : problem.touch_points) {
    c.touch_base.push_back(robot_scale * mm * t.base);
    c.touch_index.push_back(t.index);
  }
  std::size_t total = 0;
  for (const Capture& capture : problem.captures) total += capture.points.size();
  // Sized for every capture point and written by position (no capacity check per point), then
  // cut to the matched ones.
  c.camera.resize(total);
  c.end.resize(total);
  c.capture.resize(total);
  c.touch.resize(total);
  c.end_to_base.reserve(problem.captures.size());
  const double camera_mm = camera_scale * mm;
  std::size_t m = 0;
  for (std::size_t j = 0; j < problem.captures.size(); ++j) {
    const Capture& capture = problem.captures[j];
    Eigen::Isometry3d end_to_base = pose_to_transform(capture.pose, format);
    end_to_base.translation() *= robot_scale;
    c.end_to_base.push_back(end_to_base);
    const Eigen::Isometry3d base_to_end = end_to_base.inverse();
    for (const CapturePoint& p : capture.points) {
      const int k = lookup.find(p.index);
      if (k < 0) continue;  // reported as missing_touch_point
      c.camera[m] = camera_mm * p.camera;
      c.end[m] = base_to_end * c.touch_base[static_cast<std::size_t>(k)];
      c.capture[m] = static_cast<int>(j);
      c.touch[m] = k;
      ++m;
    }
  }
  c.camera.resize(m);
  c.end.resize(m);
  c.capture.resize(m);
  c.touch.resize(m);
  return c;
}

}  // namespace handeye
