#pragma once
// What the simulated TOF camera sees, placed in the robot base frame (mm). Every object carries
// its TOF (near-infrared) reflectance, which drives the amplitude image and the depth noise, and
// its visible BGR colour for the registered colour image. These are ground truth: tests compare
// what the pipeline measures against them.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "handeye/core/board.hpp"

namespace handeye::drivers {

// The printed circle board (board.hpp frame: origin at circle 0, z into the board) lying on a
// backing plate. Light and dark print follow spec.polarity; the cross in each circle is drawn in
// the light colour on a dark circle (and dark on a light one).
struct BoardPlacement {
  BoardSpec spec;
  Eigen::Isometry3d board_to_base = Eigen::Isometry3d::Identity();
  double light_reflectance = 0.85;  // white paper at 850 nm
  double dark_reflectance = 0.10;   // laser-toner black at 850 nm
  Eigen::Vector3d light_bgr{235, 238, 240};
  Eigen::Vector3d dark_bgr{25, 25, 25};
  double backing_thickness_mm = 5.0;  // the plate under the sheet, seen at the board edge

  // Centre of circle `index` in the base frame.
  Eigen::Vector3d circle_center_base(int index) const {
    return board_to_base * spec.circle_center(index);
  }
};

// A peach: a Lambertian sphere whose colour blends from `base_bgr` (shaded side) to `blush_bgr`
// toward `blush_direction` (base frame), as sun-ripened fruit does.
struct Peach {
  Eigen::Vector3d center_base = Eigen::Vector3d::Zero();
  double radius_mm = 35.0;                 // 25-45 mm
  Eigen::Vector3d base_bgr{40, 170, 235};  // orange-yellow
  Eigen::Vector3d blush_bgr{45, 50, 200};  // red
  Eigen::Vector3d blush_direction{0, 0, 1};
  double reflectance = 0.55;
};

// A leaf: a flat elliptic disc (semi-axes along `major_axis` and normal × major_axis).
struct Leaf {
  Eigen::Vector3d center_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal{1, 0, 0};
  Eigen::Vector3d major_axis{0, 0, 1};
  double semi_major_mm = 45.0;
  double semi_minor_mm = 22.0;
  Eigen::Vector3d bgr{40, 140, 55};
  double reflectance = 0.50;  // leaves are bright in the near infrared
};

// A branch: a capsule (cylinder with hemispherical ends) from a to b.
struct Branch {
  Eigen::Vector3d a_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_base = Eigen::Vector3d::Zero();
  double radius_mm = 8.0;
  Eigen::Vector3d bgr{35, 60, 90};
  double reflectance = 0.30;
};

// An infinite plane (table top, far wall): points p with normal · p = offset_mm.
struct BackgroundPlane {
  Eigen::Vector3d normal{0, 0, 1};
  double offset_mm = 0.0;
  Eigen::Vector3d bgr{90, 130, 170};
  double reflectance = 0.40;
};

struct SimScene {
  std::optional<BoardPlacement> board;
  std::vector<Peach> peaches;
  std::vector<Leaf> leaves;
  std::vector<Branch> branches;
  std::vector<BackgroundPlane> planes;  // table, wall, floor
  // Visible-light direction (base frame, pointing from the scene toward the light) for the
  // colour image's Lambertian shading, and the ambient share.
  Eigen::Vector3d light_direction{-0.4, 0.3, 1.0};
  double ambient = 0.35;
};

}  // namespace handeye::drivers
