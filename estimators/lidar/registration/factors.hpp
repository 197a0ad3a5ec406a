// Registration factors: the residual of one correspondence (source point i, already moved by the
// current estimate T to p = T s_i, and target point q_j) and its contribution to the Gauss-Newton
// normal equations on the SE(3) tangent.
//
// The update is applied on the left, T <- exp(xi) T with xi = (rho, phi) as in geom::exp_se3, so
// for p = T s the Jacobian of exp(xi) p at xi = 0 is  dp/dxi = [ I  -[p]x ].
//
//   point-to-point (Besl & McKay 1992; dissertation eq. 3.1):
//     r = p - q,  e = |r|,  H += w J^T J,  g += w J^T r,  J = [I  -[p]x]
//   point-to-plane (Chen & Medioni 1992; dissertation eq. 3.2), n the target normal at q:
//     r = n.(p - q),  e = |r|,  J = [n^T  (p x n)^T]
//   GICP plane-to-plane (Segal et al. 2009, eq. 2), covariances C_q (target) and C_s (source):
//     r = p - q,  M = (C_q + R C_s R^T)^-1,  e = sqrt(r^T M r),  H += w J^T M J,  g += w J^T M r
//
// Each factor is a small struct with error() and linearize(); the registration loop is a
// template over it, so there is no virtual call per point.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <vector>

#include "estimators/lidar/registration/point_geometry.hpp"

namespace sb::est {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The normal equations H xi = -g summed over correspondences, with the robust cost and the count
// of correspondences that carry weight.
struct LinearSystem {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double cost = 0.0;
  std::size_t inliers = 0;

  LinearSystem& operator+=(const LinearSystem& o) {
    H += o.H;
    g += o.g;
    cost += o.cost;
    inliers += o.inliers;
    return *this;
  }
};

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

inline Eigen::Matrix<double, 3, 6> point_jacobian(const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 3, 6> j;
  j.leftCols<3>().setIdentity();
  j.rightCols<3>() = -skew(p);
  return j;
}

struct PointToPointFactor {
  static constexpr bool kNeedsTargetGeometry = false;
  const std::vector<Eigen::Vector3f>* target = nullptr;

  double error(const Eigen::Vector3d& p, std::uint32_t j, std::size_t) const {
    return (p - (*target)[j].cast<double>()).norm();
  }
  void linearize(const Eigen::Vector3d& p, std::uint32_t j, std::size_t, double w,
                 LinearSystem& s) const {
    const Eigen::Vector3d r = p - (*target)[j].cast<double>();
    const Eigen::Matrix<double, 3, 6> J = point_jacobian(p);
    s.H.noalias() += w * J.transpose() * J;
    s.g.noalias() += w * J.transpose() * r;
  }
};

struct PointToPlaneFactor {
  static constexpr bool kNeedsTargetGeometry = true;
  const std::vector<Eigen::Vector3f>* target = nullptr;
  const std::vector<PointGeometry>* target_geometry = nullptr;

  double signed_error(const Eigen::Vector3d& p, std::uint32_t j) const {
    return (*target_geometry)[j].normal.dot(p - (*target)[j].cast<double>());
  }
  double error(const Eigen::Vector3d& p, std::uint32_t j, std::size_t) const {
    return std::abs(signed_error(p, j));
  }
  void linearize(const Eigen::Vector3d& p, std::uint32_t j, std::size_t, double w,
                 LinearSystem& s) const {
    const Eigen::Vector3d& n = (*target_geometry)[j].normal;
    Vector6d J;
    J << n, p.cross(n);
    s.H.noalias() += w * J * J.transpose();
    s.g.noalias() += (w * signed_error(p, j)) * J;
  }
};

struct GicpFactor {
  static constexpr bool kNeedsTargetGeometry = true;
  const std::vector<Eigen::Vector3f>* target = nullptr;
  const std::vector<PointGeometry>* target_geometry = nullptr;
  const std::vector<Eigen::Matrix3d>* source_covariance = nullptr;  // one per source point
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();           // R of the current T

  Eigen::Matrix3d information(std::uint32_t j, std::size_t i) const {
    const Eigen::Matrix3d c = (*target_geometry)[j].covariance +
                              rotation * (*source_covariance)[i] * rotation.transpose();
    return c.inverse();
  }
  double error(const Eigen::Vector3d& p, std::uint32_t j, std::size_t i) const {
    const Eigen::Vector3d r = p - (*target)[j].cast<double>();
    return std::sqrt(std::max(0.0, r.dot(information(j, i) * r)));
  }
  void linearize(const Eigen::Vector3d& p, std::uint32_t j, std::size_t i, double w,
                 LinearSystem& s) const {
    const Eigen::Vector3d r = p - (*target)[j].cast<double>();
    const Eigen::Matrix3d m = information(j, i);
    const Eigen::Matrix<double, 3, 6> J = point_jacobian(p);
    const Eigen::Matrix<double, 6, 3> jtm = J.transpose() * m;
    s.H.noalias() += w * jtm * J;
    s.g.noalias() += w * jtm * r;
  }
};

}  // namespace sb::est
