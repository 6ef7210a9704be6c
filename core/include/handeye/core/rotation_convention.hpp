#pragma once
// Rotation conventions of robot controllers, named by the matrix product so nobody has to guess.
//   "Rx*Ry*Rz"   [a,b,c]      R = Rx(a)·Ry(b)·Rz(c)   the paper's formula (2)
//   "Rz*Ry*Rx"   [a,b,c]      R = Rz(c)·Ry(b)·Rx(a)   fixed-axis X-Y-Z roll/pitch/yaw (JAKA
//                                                     TCP/IP, FANUC W-P-R, Yaskawa, ROS RPY)
//   "kuka-abc"   [A,B,C]      R = Rz(A)·Ry(B)·Rx(C)   KUKA
//   "Rz*Ry*Rz"   [O,A,T]      R = Rz(O)·Ry(A)·Rz(T)   Kawasaki OAT
//   "rotvec"     [rx,ry,rz]   axis·angle, always radians (Universal Robots)
//   "quaternion" [qw,qx,qy,qz] unit quaternion, scalar first
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "handeye/core/units.hpp"

namespace handeye {

enum class RotationConvention { rx_ry_rz, rz_ry_rx, kuka_abc, rz_ry_rz, rotvec, quaternion };

inline constexpr RotationConvention kAllRotationConventions[] = {
    RotationConvention::rx_ry_rz, RotationConvention::rz_ry_rx, RotationConvention::kuka_abc,
    RotationConvention::rz_ry_rz, RotationConvention::rotvec,   RotationConvention::quaternion};

std::string_view to_string(RotationConvention convention);
std::optional<RotationConvention> parse_rotation_convention(std::string_view text);

// Number of rotation parameters: 4 for a quaternion, 3 otherwise.
std::size_t rotation_parameter_count(RotationConvention convention);
// Whether `unit` applies to the parameters (false for rotvec, always radians, and quaternion).
bool uses_angle_unit(RotationConvention convention);

// Builds R from the parameters. The size must match rotation_parameter_count (checked by
// callers that own field names; here it is a precondition). A quaternion is normalized.
Eigen::Matrix3d rotation_from_parameters(RotationConvention convention,
                                         std::span<const double> parameters, AngleUnit unit);

// The inverse of rotation_from_parameters: parameters that rebuild `rotation`. Euler angles come
// from the principal branch (middle angle in [-90°, 90°] for the Rx/Ry/Rz products, [0°, 180°]
// for Rz*Ry*Rz); at gimbal lock one free angle is set to zero.
std::vector<double> rotation_to_parameters(RotationConvention convention,
                                           const Eigen::Matrix3d& rotation, AngleUnit unit);

// sin and cos of an angle in degrees. The reduction to r in [−45°, 45°] and a quadrant is exact
// in degrees (x − 90·k has no rounding error), so multiples of 90° give exact 0 and ±1, and only
// r·π/180 and the polynomials round (within a few 1e-16 of std::sin/std::cos of x·π/180); about a
// quarter of the instructions of libm's sincos, which the pose conversion of every capture pays
// three times. |x| beyond 1e9 degrees and non-finite x go to std::sin/std::cos.
struct SinCos {
  double sin = 0.0, cos = 1.0;
};
SinCos sin_cos_degrees(double degrees);
// The three angles of an Euler rotation at once, in one vector evaluation: the same bits as three
// calls of the one-angle form.
std::array<SinCos, 3> sin_cos_degrees(const std::array<double, 3>& degrees);

Eigen::Matrix3d rotation_x(double radians);
Eigen::Matrix3d rotation_y(double radians);
Eigen::Matrix3d rotation_z(double radians);

}  // namespace handeye
