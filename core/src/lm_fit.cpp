#include "handeye/core/lm_fit.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <memory>

namespace handeye {
namespace {

struct PointCost {
  Eigen::Vector3d camera, end;
  template <typename T>
  bool operator()(const T* const angle_axis, const T* const translation, T* residual) const {
    const T p[3] = {T(camera.x()), T(camera.y()), T(camera.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(angle_axis, p, q);
    residual[0] = T(end.x()) - (q[0] + translation[0]);  // formula (17)
    residual[1] = T(end.y()) - (q[1] + translation[1]);
    residual[2] = T(end.z()) - (q[2] + translation[2]);
    return true;
  }
};

std::unique_ptr<ceres::LossFunction> make_loss(LmLoss loss, double scale) {
  switch (loss) {
    case LmLoss::none:
      return nullptr;
    case LmLoss::huber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case LmLoss::cauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case LmLoss::soft_l1:
      return std::make_unique<ceres::SoftLOneLoss>(scale);
  }
  return nullptr;
}

}  // namespace

LmFitResult fit_rigid_lm(std::span<const Eigen::Vector3d> camera,
                         std::span<const Eigen::Vector3d> end, const Eigen::Isometry3d& start,
                         const LmFitOptions& options) {
  LmFitResult result;
  const Eigen::AngleAxisd start_rotation(start.linear());
  Eigen::Vector3d angle_axis = start_rotation.angle() * start_rotation.axis();
  Eigen::Vector3d translation = start.translation();

  // The problem owns nothing of ours: the loss object is shared by every block and freed here.
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(options.loss, options.loss_scale_mm);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t i = 0; i < camera.size(); ++i)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PointCost, 3, 3, 3>(new PointCost{camera[i], end[i]}),
        loss.get(), angle_axis.data(), translation.data());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return result;

  const double angle = angle_axis.norm();
  result.camera_to_end.linear() =
      angle > 0.0 ? Eigen::AngleAxisd(angle, angle_axis / angle).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
  result.camera_to_end.translation() = translation;
  result.iterations = static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.weights.assign(camera.size(), 1.0);
  if (loss) {
    for (std::size_t i = 0; i < camera.size(); ++i) {
      const double s = (end[i] - result.camera_to_end * camera[i]).squaredNorm();
      double rho[3];
      loss->Evaluate(s, rho);
      result.weights[i] = rho[1];
    }
  }
  result.ok = true;
  return result;
}

}  // namespace handeye
