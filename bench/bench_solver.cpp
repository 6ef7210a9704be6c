// The hand-eye solver at the paper's scale (n = 40: 4 touch points x 10 captures), every method
// through solve(), the bare rigid fits, and two peers: Eigen::umeyama and PCL's SVD estimator.
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/transformation_estimation_svd.h>

#include <Eigen/Geometry>

#include "handeye/core/correspondences.hpp"
#include "handeye/core/dual_quaternion_fit.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

using namespace handeye;

namespace {

// stated: the problem carries its noise (point covariances, touch σ), so robust finishes with
// the joint refinement.
const SyntheticHandEye& problem(bool stated = false) {
  auto make = [](bool state_noise) {
    SyntheticHandEyeSpec spec;
    spec.seed = 1;
    spec.captures = 10;
    spec.state_noise = state_noise;
    return make_synthetic_hand_eye(spec);
  };
  static const SyntheticHandEye plain = make(false), with_noise = make(true);
  return stated ? with_noise : plain;
}

const Correspondences& correspondences() {
  static const Correspondences c = build_correspondences(problem().problem);
  return c;
}

void BM_Solve(benchmark::State& state, SolverMethod method, bool check_conventions,
              bool stated_noise = false) {
  SolverOptions options;
  options.method = method;
  options.check_conventions = check_conventions;
  const HandEyeProblem& p = problem(stated_noise).problem;
  for (auto _ : state) {
    HandEyeResult r = solve(options, p);
    benchmark::DoNotOptimize(r.camera_to_end);
  }
  state.counters["points"] = static_cast<double>(correspondences().size());
}

void BM_FitSvd(benchmark::State& state) {
  const Correspondences& c = correspondences();
  for (auto _ : state) benchmark::DoNotOptimize(fit_rigid_svd(c.camera, c.end));
}

void BM_FitDualQuaternion(benchmark::State& state) {
  const Correspondences& c = correspondences();
  for (auto _ : state) benchmark::DoNotOptimize(fit_rigid_dual_quaternion(c.camera, c.end));
}

void BM_EigenUmeyama(benchmark::State& state) {
  const Correspondences& c = correspondences();
  Eigen::Matrix3Xd src(3, c.size()), dst(3, c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = c.camera[i];
    dst.col(static_cast<Eigen::Index>(i)) = c.end[i];
  }
  for (auto _ : state) {
    Eigen::Matrix4d t = Eigen::umeyama(src, dst, false);
    benchmark::DoNotOptimize(t);
  }
}

void BM_PclTransformationEstimationSVD(benchmark::State& state) {
  const Correspondences& c = correspondences();
  pcl::PointCloud<pcl::PointXYZ> src, dst;
  for (std::size_t i = 0; i < c.size(); ++i) {
    src.push_back(pcl::PointXYZ(static_cast<float>(c.camera[i].x()),
                                static_cast<float>(c.camera[i].y()),
                                static_cast<float>(c.camera[i].z())));
    dst.push_back(pcl::PointXYZ(static_cast<float>(c.end[i].x()), static_cast<float>(c.end[i].y()),
                                static_cast<float>(c.end[i].z())));
  }
  const pcl::registration::TransformationEstimationSVD<pcl::PointXYZ, pcl::PointXYZ> estimator;
  for (auto _ : state) {
    Eigen::Matrix4f t;
    estimator.estimateRigidTransformation(src, dst, t);
    benchmark::DoNotOptimize(t);
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_Solve, svd, SolverMethod::svd, false);
BENCHMARK_CAPTURE(BM_Solve, danish_svd, SolverMethod::danish_svd, false);
BENCHMARK_CAPTURE(BM_Solve, huber_svd, SolverMethod::huber_svd, false);
BENCHMARK_CAPTURE(BM_Solve, igg1_svd, SolverMethod::igg1_svd, false);
BENCHMARK_CAPTURE(BM_Solve, igg3_svd, SolverMethod::igg3_svd, false);
BENCHMARK_CAPTURE(BM_Solve, lm, SolverMethod::lm, false);
BENCHMARK_CAPTURE(BM_Solve, danish_dq, SolverMethod::danish_dq, false);
BENCHMARK_CAPTURE(BM_Solve, robust, SolverMethod::robust, false);
// With the convention checks on (the default): they re-solve only when the declared fit is poor.
BENCHMARK_CAPTURE(BM_Solve, robust_with_checks, SolverMethod::robust, true);
// The noise stated in the problem: robust with its joint refinement.
BENCHMARK_CAPTURE(BM_Solve, robust_joint_refinement, SolverMethod::robust, false, true);
BENCHMARK(BM_FitSvd);
BENCHMARK(BM_FitDualQuaternion);
BENCHMARK(BM_EigenUmeyama);
BENCHMARK(BM_PclTransformationEstimationSVD);

BENCHMARK_MAIN();
