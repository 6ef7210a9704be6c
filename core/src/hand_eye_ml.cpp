#include "handeye/core/hand_eye_ml.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "handeye/core/rigid_fit.hpp"

namespace handeye {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

struct State {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  std::vector<Eigen::Vector3d> touch;
};

// Whether the touch centres are parameters (with the touches as their priors), or taken as exact.
bool touch_nuisance(const HandEyeMlInput& in) {
  return in.touch_sigma_mm > 0.0 || !in.touch_sigmas_mm.empty();
}

// The prior weight of touch k: its robust weight over its σ².
double touch_weight(const HandEyeMlInput& in, std::size_t k) {
  const double sigma = in.touch_sigmas_mm.empty() ? in.touch_sigma_mm : in.touch_sigmas_mm[k];
  return (in.touch_weights.empty() ? 1.0 : in.touch_weights[k]) / (sigma * sigma);
}

double cost_of(const HandEyeMlInput& in, const std::vector<Eigen::Matrix3d>& weights,
               const State& s) {
  double cost = 0.0;
  for (std::size_t i = 0; i < in.observations.size(); ++i) {
    const MlObservation& o = in.observations[i];
    const Eigen::Vector3d p_end = in.end_to_base[o.capture].inverse() * s.touch[o.touch];
    const Eigen::Vector3d e = o.camera - s.rotation.transpose() * (p_end - s.translation);
    cost += e.dot(weights[i] * e);
  }
  if (touch_nuisance(in))
    for (std::size_t k = 0; k < s.touch.size(); ++k)
      cost += touch_weight(in, k) * (in.touch_measured[k] - s.touch[k]).squaredNorm();
  return cost;
}

}  // namespace

HandEyeMlEstimate hand_eye_ml_estimate(const HandEyeMlInput& in) {
  HandEyeMlEstimate out;
  const int captures = static_cast<int>(in.end_to_base.size());
  const int touches = static_cast<int>(in.touch_measured.size());
  if (in.observations.size() < 3) {
    out.error = "observations: at least 3 are needed";
    return out;
  }
  if (!std::isfinite(in.touch_sigma_mm) || in.touch_sigma_mm < 0.0) {
    out.error = "touch_sigma_mm: must be finite and >= 0";
    return out;
  }
  auto bad_weights = [](const std::vector<double>& w, std::size_t n) {
    if (w.empty()) return false;
    if (w.size() != n) return true;
    for (double v : w)
      if (!(v >= 0.0 && v <= 1.0)) return true;
    return false;
  };
  if (bad_weights(in.observation_weights, in.observations.size())) {
    out.error = "observation_weights: one per observation, each in [0, 1]";
    return out;
  }
  if (bad_weights(in.touch_weights, in.touch_measured.size())) {
    out.error = "touch_weights: one per touch point, each in [0, 1]";
    return out;
  }
  if (!in.touch_sigmas_mm.empty()) {
    bool ok = in.touch_sigmas_mm.size() == in.touch_measured.size();
    for (double v : in.touch_sigmas_mm) ok = ok && std::isfinite(v) && v > 0.0;
    if (!ok) {
      out.error = "touch_sigmas_mm: one per touch point, each finite and > 0";
      return out;
    }
  }
  std::vector<Eigen::Matrix3d> weights;
  for (std::size_t i = 0; i < in.observations.size(); ++i) {
    const MlObservation& o = in.observations[i];
    const std::string field = "observations[" + std::to_string(i) + "]";
    if (o.capture < 0 || o.capture >= captures || o.touch < 0 || o.touch >= touches) {
      out.error = field + ": capture or touch index out of range";
      return out;
    }
    const Eigen::LLT<Eigen::Matrix3d> llt(o.camera_covariance);
    if (!o.camera.allFinite() || !o.camera_covariance.allFinite() || llt.info() != Eigen::Success) {
      out.error = field + ": camera point or covariance not finite / not positive definite";
      return out;
    }
    weights.push_back((in.observation_weights.empty() ? 1.0 : in.observation_weights[i]) *
                      o.camera_covariance.inverse());
  }

  State s;
  if (!in.initial_touch.empty() && in.initial_touch.size() != in.touch_measured.size()) {
    out.error = "initial_touch: one per touch point";
    return out;
  }
  s.touch = in.initial_touch.empty() ? in.touch_measured : in.initial_touch;
  if (in.initial) {
    s.rotation = in.initial->linear();
    s.translation = in.initial->translation();
  } else {
    std::vector<Eigen::Vector3d> cam, end;
    for (const MlObservation& o : in.observations) {
      cam.push_back(o.camera);
      end.push_back(in.end_to_base[o.capture].inverse() * in.touch_measured[o.touch]);
    }
    const RigidFit fit = fit_rigid_svd(cam, end);
    if (!fit.ok) {
      out.error = "observations: no initial rigid fit";
      return out;
    }
    s.rotation = fit.camera_to_end.linear();
    s.translation = fit.camera_to_end.translation();
  }

  const bool nuisance = touch_nuisance(in);
  const int n = 6 + (nuisance ? 3 * touches : 0);
  double cost = cost_of(in, weights, s);
  Eigen::MatrixXd last_h;  // the normal equations of the last step: their inverse is the covariance
  for (out.iterations = 0; out.iterations < in.max_iterations; ++out.iterations) {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    const Eigen::Matrix3d r_t = s.rotation.transpose();
    // By blocks (X, then each touch centre): fixed-size products, no heap per observation.
    for (std::size_t i = 0; i < in.observations.size(); ++i) {
      const MlObservation& o = in.observations[i];
      const Eigen::Isometry3d& t_j = in.end_to_base[o.capture];
      const Eigen::Vector3d p_end = t_j.inverse() * s.touch[o.touch];
      const Eigen::Vector3d e = o.camera - r_t * (p_end - s.translation);
      Eigen::Matrix<double, 3, 6> a;  // ∂model/∂(δθ, δt)
      a.leftCols<3>() = r_t * skew(p_end - s.translation);
      a.rightCols<3>() = -r_t;
      const Eigen::Matrix<double, 6, 3> a_w = a.transpose() * weights[i];
      h.topLeftCorner<6, 6>() += a_w * a;
      g.head<6>() += a_w * e;
      if (nuisance) {
        const Eigen::Matrix3d b = r_t * t_j.linear().transpose();  // ∂model/∂δb_k
        const Eigen::Matrix3d b_w = b.transpose() * weights[i];
        const int at = 6 + 3 * o.touch;
        h.block<6, 3>(0, at) += a_w * b;
        h.block<3, 3>(at, at) += b_w * b;
        g.segment<3>(at) += b_w * e;
      }
    }
    if (nuisance) h.bottomLeftCorner(n - 6, 6) = h.topRightCorner(6, n - 6).transpose();
    if (nuisance) {
      for (int k = 0; k < touches; ++k) {
        const double w = touch_weight(in, static_cast<std::size_t>(k));
        h.block<3, 3>(6 + 3 * k, 6 + 3 * k) += w * Eigen::Matrix3d::Identity();
        g.segment<3>(6 + 3 * k) += w * (in.touch_measured[k] - s.touch[k]);
      }
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(h);
    if (ldlt.info() != Eigen::Success) {
      out.error = "observations: singular normal equations (degenerate geometry)";
      return out;
    }
    const Eigen::VectorXd delta = ldlt.solve(g);
    last_h = h;
    // Step halving keeps the iteration monotone far from the solution.
    State next;
    double next_cost = cost;
    double step = 1.0;
    for (int tries = 0; tries < 20; ++tries, step *= 0.5) {
      next = s;
      const Eigen::Vector3d d_theta = step * delta.head<3>();
      if (d_theta.norm() > 0.0)
        next.rotation =
            Eigen::AngleAxisd(d_theta.norm(), d_theta.normalized()).toRotationMatrix() * s.rotation;
      next.translation += step * delta.segment<3>(3);
      if (nuisance)
        for (int k = 0; k < touches; ++k) next.touch[k] += step * delta.segment<3>(6 + 3 * k);
      next_cost = cost_of(in, weights, next);
      if (next_cost <= cost) break;
    }
    const double change = step * (delta.head<3>().norm() + delta.segment<3>(3).norm());
    if (next_cost <= cost) {
      s = next;
      cost = next_cost;
    }
    if (change < 1e-10 || !(next_cost <= cost)) {
      out.converged = true;
      ++out.iterations;
      break;
    }
  }
  if (in.want_covariance && last_h.size() > 0)
    out.covariance = last_h.ldlt().solve(Eigen::MatrixXd::Identity(n, n)).topLeftCorner<6, 6>();
  out.ok = true;
  out.camera_to_end.linear() = s.rotation;
  out.camera_to_end.translation() = s.translation;
  out.touch_base = s.touch;
  out.cost = cost;
  return out;
}

}  // namespace handeye
