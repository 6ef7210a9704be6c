#include "handeye/drivers/simulation.hpp"

#include <cmath>

#include "handeye/core/rotation_convention.hpp"

namespace handeye::drivers {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d make_transform(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = r;
  x.translation() = t;
  return x;
}

// The board's centre (middle of the circle grid) in the base frame.
Eigen::Vector3d grid_center_base(const BoardPlacement& b) {
  return b.board_to_base * Eigen::Vector3d((b.spec.cols - 1) * b.spec.spacing_mm / 2,
                                           (b.spec.rows - 1) * b.spec.spacing_mm / 2, 0.0);
}

// A camera `distance` from `target` whose optical axis is tilted `tilt` from the vertical toward
// azimuth `azimuth` (from base +x), rolled by `roll` about its axis. Image "down" points roughly
// toward the robot (base -x), as an arm reaching over the table holds it.
Eigen::Isometry3d camera_looking_at(const Eigen::Vector3d& target, double distance, double tilt,
                                    double azimuth, double roll) {
  const Eigen::Vector3d offset(std::sin(tilt) * std::cos(azimuth),
                               std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
  const Eigen::Vector3d position = target + distance * offset;
  const Eigen::Vector3d z = -offset;
  Eigen::Vector3d y = Eigen::Vector3d(-1, 0, 0);
  y = (y - y.dot(z) * z).normalized();
  y = Eigen::AngleAxisd(roll, z) * y;
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d r;
  r << x, y, z;
  return make_transform(r, position);
}

}  // namespace

CameraModel default_tof_camera_model() {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = 572.4;
  c.fy = 571.9;
  c.cx = 321.8;
  c.cy = 238.3;
  c.k1 = -0.118;
  c.k2 = 0.062;
  c.p1 = 0.0006;
  c.p2 = -0.0004;
  c.k3 = 0.0;
  return c;
}

Eigen::Isometry3d default_camera_to_end() {
  // The camera hangs beside the flange, 72 mm off its axis and 41 mm forward, looking along the
  // flange z axis but for a mounting error of a degree or two.
  return make_transform(rotation_z(0.9 * kDeg) * rotation_y(-1.3 * kDeg) * rotation_x(1.7 * kDeg),
                        Eigen::Vector3d(-2.8, 72.4, 41.5));
}

BoardPlacement default_board_placement() {
  BoardPlacement b;  // the default 4 x 5 board of board.hpp on a 5 mm plate
  // Flat on the table, printed side up (board z = base -z), rows running along base -y, turned
  // 6 degrees about the vertical.
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(-1, 0, 0);
  r.col(2) = Eigen::Vector3d(0, 0, -1);
  r = rotation_z(6.0 * kDeg) * r;
  b.board_to_base = make_transform(r, Eigen::Vector3d::Zero());
  // Put the grid centre at (420, 0) on the plate's top face.
  const Eigen::Vector3d centre_in_board((b.spec.cols - 1) * b.spec.spacing_mm / 2,
                                        (b.spec.rows - 1) * b.spec.spacing_mm / 2, 0.0);
  b.board_to_base.translation() =
      Eigen::Vector3d(420, 0, b.backing_thickness_mm) - r * centre_in_board;
  return b;
}

std::vector<Peach> default_peaches() {
  // Six peaches hanging 0.65-0.75 m in front of the picking pose, within the arm's reach.
  const Eigen::Vector3d sun(-0.8, 0.3, 0.6);
  std::vector<Peach> peaches;
  auto add = [&](Eigen::Vector3d c, double r, Eigen::Vector3d base, Eigen::Vector3d blush) {
    Peach p;
    p.center_base = c;
    p.radius_mm = r;
    p.base_bgr = base;
    p.blush_bgr = blush;
    p.blush_direction = sun;
    peaches.push_back(p);
  };
  add({780, 60, 480}, 36, {40, 170, 235}, {45, 50, 200});
  add({810, -40, 520}, 32, {50, 185, 240}, {40, 60, 215});
  add({795, 110, 400}, 40, {35, 150, 230}, {40, 45, 190});
  add({830, -120, 430}, 34, {45, 175, 238}, {50, 55, 205});
  add({770, -10, 380}, 30, {40, 160, 232}, {45, 50, 195});
  add({800, 20, 570}, 38, {38, 165, 236}, {42, 48, 198});
  return peaches;
}

SimulationConfig default_simulation() {
  SimulationConfig s;
  s.scene.board = default_board_placement();
  s.scene.peaches = default_peaches();

  auto leaf = [&](Eigen::Vector3d c, Eigen::Vector3d n, Eigen::Vector3d major, double a, double b,
                  Eigen::Vector3d bgr) {
    Leaf l;
    l.center_base = c;
    l.normal = n;
    l.major_axis = major;
    l.semi_major_mm = a;
    l.semi_minor_mm = b;
    l.bgr = bgr;
    s.scene.leaves.push_back(l);
  };
  // In front of peaches 5 and 3 (partly hiding them), and around the cluster.
  leaf({738, -25, 395}, {-1, 0.2, 0.1}, {0.2, 0.5, 1}, 42, 20, {40, 140, 55});
  leaf({748, 128, 425}, {-1, -0.3, 0.2}, {0, 1, -0.6}, 45, 22, {35, 125, 50});
  leaf({790, -80, 470}, {-1, 0.5, 0.3}, {0, 0.3, 1}, 40, 18, {45, 150, 60});
  leaf({840, 150, 520}, {-1, -0.2, 0.4}, {0, 1, 0.8}, 48, 22, {38, 135, 52});
  leaf({850, -60, 610}, {-1, 0.1, -0.3}, {0, 1, 0.2}, 46, 21, {42, 145, 58});
  leaf({820, 170, 350}, {-1, 0.4, 0}, {0.2, 0, 1}, 44, 20, {36, 130, 48});
  leaf({845, -170, 520}, {-1, -0.3, 0.2}, {0, 0.6, 1}, 42, 19, {40, 138, 55});

  auto branch = [&](Eigen::Vector3d a, Eigen::Vector3d b, double r) {
    Branch br;
    br.a_base = a;
    br.b_base = b;
    br.radius_mm = r;
    br.bgr = {70, 78, 88};
    s.scene.branches.push_back(br);
  };
  branch({880, -260, 660}, {870, 240, 330}, 11);
  for (const Peach& p : s.scene.peaches)  // a stalk from each peach up to the branch
    branch(p.center_base + Eigen::Vector3d(20, 0, p.radius_mm * 0.8),
           Eigen::Vector3d(875, p.center_base.y(), p.center_base.z() + 60), 4);

  BackgroundPlane table;  // table top at z = 0, light wood
  table.normal = {0, 0, 1};
  table.offset_mm = 0;
  table.bgr = {120, 135, 150};
  table.reflectance = 0.40;
  BackgroundPlane wall;  // far wall 1.6 m in front of the robot
  wall.normal = {1, 0, 0};
  wall.offset_mm = 1600;
  wall.bgr = {200, 202, 196};
  wall.reflectance = 0.60;
  s.scene.planes = {table, wall};

  s.camera.renderer.camera = default_tof_camera_model();
  s.camera.camera_to_end = default_camera_to_end();

  s.robot.format = PoseFormat{RotationConvention::rz_ry_rx, Units{}};
  s.robot.tcp_offset = make_transform(Eigen::Matrix3d::Identity(), {0.4, -0.3, 152.0});

  const Eigen::Isometry3d end_to_camera = s.camera.camera_to_end.inverse();
  const Eigen::Vector3d target = grid_center_base(*s.scene.board);
  struct View {
    double distance, tilt_deg, azimuth_deg, roll_deg;
  };
  // 0.5 to 0.9 m, tilted up to 25 degrees from every side the arm can reach.
  const View views[] = {{500, 0, 0, 0},       {560, 15, 180, 5},  {620, 20, 90, -8},
                        {680, 20, -90, 10},   {740, 25, 150, -4}, {800, 15, -150, 6},
                        {860, 25, -160, -10}, {900, 10, 170, 3}};
  for (const View& v : views) {
    const Eigen::Isometry3d camera_to_base = camera_looking_at(
        target, v.distance, v.tilt_deg * kDeg, v.azimuth_deg * kDeg, v.roll_deg * kDeg);
    s.taught_poses.push_back(transform_to_pose(camera_to_base * end_to_camera, s.robot.format));
  }
  s.robot.home_end_to_base =
      camera_looking_at(target + Eigen::Vector3d(-120, 0, 0), 450, 0, 0, 0) * end_to_camera;

  // Picking pose: camera 0.45 m above the table looking straight ahead at the peaches.
  Eigen::Matrix3d pick;
  pick.col(2) = Eigen::Vector3d(1, 0, 0);   // optical axis forward
  pick.col(1) = Eigen::Vector3d(0, 0, -1);  // image down = world down
  pick.col(0) = pick.col(1).cross(pick.col(2));
  s.picking_pose =
      transform_to_pose(make_transform(pick, {100, 0, 470}) * end_to_camera, s.robot.format);
  return s;
}

SimulatedRig make_simulated_rig(const SimulationConfig& config) {
  SimulatedRig rig;
  rig.robot = std::make_shared<SimulatedRobot>(config.robot);
  std::weak_ptr<SimulatedRobot> robot = rig.robot;
  rig.camera = std::make_shared<SimulatedCamera>(config.camera, config.scene, [robot]() {
    if (auto r = robot.lock()) return r->end_to_base_now();
    return Eigen::Isometry3d::Identity();
  });
  return rig;
}

}  // namespace handeye::drivers
