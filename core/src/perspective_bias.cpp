#include "handeye/core/perspective_bias.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace handeye {

Eigen::Vector2d ellipse_center_offset(const Eigen::Matrix3d& h, const Eigen::Vector2d& c,
                                      double r) {
  Eigen::Matrix3d circle;
  circle << 1, 0, -c.x(), 0, 1, -c.y(), -c.x(), -c.y(), c.squaredNorm() - r * r;
  const Eigen::Matrix3d hinv = h.inverse();
  const Eigen::Matrix3d conic = hinv.transpose() * circle * hinv;
  // Centre of the conic: the point where its gradient vanishes.
  const Eigen::Vector2d center =
      conic.topLeftCorner<2, 2>().lu().solve(-conic.topRightCorner<2, 1>());
  const Eigen::Vector2d projected = (h * Eigen::Vector3d(c.x(), c.y(), 1.0)).hnormalized();
  return center - projected;
}

namespace {

// With lens distortion the image of a circle is no longer an ellipse and the centre of the
// ellipse fitted to it is shifted further: predict that fit from the model (sample the printed
// outline, map it through `h` and the lens, fit an ellipse as the detector does) and return
// its offset from the distorted true centre, in pixels.
Eigen::Vector2d distorted_fit_offset(const Eigen::Matrix3d& h, const Eigen::Vector2d& c, double r,
                                     const CameraModel& camera) {
  auto to_pixel = [&](const Eigen::Vector2d& board) -> Eigen::Vector2d {
    const Eigen::Vector2d d = camera.distort((h * board.homogeneous()).hnormalized());
    return {camera.fx * d.x() + camera.cx, camera.fy * d.y() + camera.cy};
  };
  constexpr int kSamples = 72;
  std::vector<cv::Point2f> outline;
  outline.reserve(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const double a = 2.0 * M_PI * i / kSamples;
    const Eigen::Vector2d q = to_pixel(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    outline.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  }
  const cv::RotatedRect fit = cv::fitEllipse(outline);
  return Eigen::Vector2d(fit.center.x, fit.center.y) - to_pixel(c);
}

}  // namespace

std::vector<Eigen::Vector2d> correct_perspective_bias(const OrderedCircles& grid,
                                                      const BoardSpec& spec,
                                                      const CameraModel* camera) {
  const int n = static_cast<int>(grid.circles.size());
  std::vector<Eigen::Vector2d> measured(n), corrected(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d p = grid.circles[k].center;
    measured[k] = camera ? camera->undistort(Eigen::Vector2d((p.x() - camera->cx) / camera->fx,
                                                             (p.y() - camera->cy) / camera->fy))
                         : p;
  }
  corrected = measured;
  std::vector<cv::Point2d> board(n);
  for (int k = 0; k < n; ++k) board[k] = {spec.circle_center(k).x(), spec.circle_center(k).y()};
  for (int iteration = 0; iteration < 3; ++iteration) {
    std::vector<cv::Point2d> image(n);
    for (int k = 0; k < n; ++k) image[k] = {corrected[k].x(), corrected[k].y()};
    const cv::Mat hm = cv::findHomography(board, image, 0);
    if (hm.empty()) break;
    Eigen::Matrix3d h;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h(r, c) = hm.at<double>(r, c);
    for (int k = 0; k < n; ++k)
      corrected[k] = measured[k] - ellipse_center_offset(h, {board[k].x, board[k].y},
                                                         spec.circle_diameter(k) / 2.0);
  }
  if (camera && camera->has_distortion()) {
    // The fitted centre shift under the lens, predicted with the homography of the estimate
    // above and removed from the measured pixel centres.
    std::vector<cv::Point2d> image(n);
    for (int k = 0; k < n; ++k) image[k] = {corrected[k].x(), corrected[k].y()};
    const cv::Mat hm = cv::findHomography(board, image, 0);
    if (!hm.empty()) {
      Eigen::Matrix3d h;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) h(r, c) = hm.at<double>(r, c);
      for (int k = 0; k < n; ++k)
        corrected[k] =
            grid.circles[k].center - distorted_fit_offset(h, {board[k].x, board[k].y},
                                                          spec.circle_diameter(k) / 2.0, *camera);
      return corrected;
    }
  }
  if (camera)
    for (Eigen::Vector2d& q : corrected) {
      const Eigen::Vector2d d = camera->distort(q);
      q = {camera->fx * d.x() + camera->cx, camera->fy * d.y() + camera->cy};
    }
  return corrected;
}

}  // namespace handeye
