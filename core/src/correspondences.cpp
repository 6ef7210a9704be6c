#include "handeye/core/correspondences.hpp"

#include <algorithm>
#include <utility>

namespace handeye {

Correspondences build_correspondences(const HandEyeProblem& problem) {
  return build_correspondences(problem, problem.format, 1.0, 1.0);
}

Correspondences build_correspondences(const HandEyeProblem& problem, const PoseFormat& format,
                                      double camera_scale, double robot_scale) {
  const double mm = millimetres_per(problem.format.units.length);
  Correspondences c;
  // (board index, touch position) sorted by index: a handful of touch points, so a binary
  // search in one vector beats a hash map's node per entry.
  std::vector<std::pair<int, int>> touch_of_index;
  touch_of_index.reserve(problem.touch_points.size());
  c.touch_base.reserve(problem.touch_points.size());
  c.touch_index.reserve(problem.touch_points.size());
  for (const TouchPoint& t : problem.touch_points) {
    touch_of_index.emplace_back(t.index, static_cast<int>(c.touch_base.size()));
    c.touch_base.push_back(robot_scale * mm * t.base);
    c.touch_index.push_back(t.index);
  }
  std::sort(touch_of_index.begin(), touch_of_index.end());
  std::size_t total = 0;
  for (const Capture& capture : problem.captures) total += capture.points.size();
  c.camera.reserve(total);
  c.end.reserve(total);
  c.capture.reserve(total);
  c.touch.reserve(total);
  c.end_to_base.reserve(problem.captures.size());
  for (std::size_t j = 0; j < problem.captures.size(); ++j) {
    const Capture& capture = problem.captures[j];
    Eigen::Isometry3d end_to_base = pose_to_transform(capture.pose, format);
    end_to_base.translation() *= robot_scale;
    c.end_to_base.push_back(end_to_base);
    const Eigen::Isometry3d base_to_end = end_to_base.inverse();
    for (const CapturePoint& p : capture.points) {
      const auto it = std::lower_bound(
          touch_of_index.begin(), touch_of_index.end(), std::pair<int, int>(p.index, 0),
          [](const auto& a, const auto& b) { return a.first < b.first; });
      if (it == touch_of_index.end() || it->first != p.index)
        continue;  // reported as missing_touch_point
      c.camera.push_back(camera_scale * mm * p.camera);
      c.end.push_back(base_to_end * c.touch_base[static_cast<std::size_t>(it->second)]);
      c.capture.push_back(static_cast<int>(j));
      c.touch.push_back(it->second);
    }
  }
  return c;
}

}  // namespace handeye
