#include "core/geometry/se3.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace sb::geom {

namespace {

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

// Left Jacobian of SO(3) and its inverse (Barfoot, State Estimation for Robotics, eq. 7.77).
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = hat(w);
  if (theta < 1e-8) return Eigen::Matrix3d::Identity() + 0.5 * W;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = hat(w);
  if (theta < 1e-8) return Eigen::Matrix3d::Identity() - 0.5 * W;
  const double half = 0.5 * theta;
  const double cot_half = std::cos(half) / std::sin(half);
  return Eigen::Matrix3d::Identity() - 0.5 * W +
         (1.0 / (theta * theta)) * (1.0 - half * cot_half) * W * W;
}

}  // namespace

Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1.0;
    R = U * svd.matrixV().transpose();
  }
  return R;
}

Pose compose(const Pose& a, const Pose& b) {
  Pose c;
  c.linear() = Eigen::Quaterniond(a.linear() * b.linear()).normalized().toRotationMatrix();
  c.translation() = a.linear() * b.translation() + a.translation();
  return c;
}

Pose inverse(const Pose& a) {
  Pose inv = Pose::Identity();
  inv.linear() = a.linear().transpose();
  inv.translation() = -(a.linear().transpose() * a.translation());
  return inv;
}

Pose between(const Pose& a, const Pose& b) { return compose(inverse(a), b); }

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  if (theta < 1e-12) return Eigen::Matrix3d::Identity() + hat(w);
  return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  // Quaternion route: well conditioned for every angle, including near pi.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  const double theta = 2.0 * std::atan2(s, q.w());
  return theta / s * v;
}

Pose exp_se3(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  Pose T = Pose::Identity();
  T.linear() = exp_so3(phi);
  T.translation() = left_jacobian(phi) * rho;
  return T;
}

Vector6d log_se3(const Pose& T) {
  const Eigen::Vector3d phi = log_so3(T.linear());
  Vector6d xi;
  xi.head<3>() = left_jacobian_inverse(phi) * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

double rotation_angle(const Eigen::Matrix3d& R) { return log_so3(R).norm(); }

Pose interpolate(const Pose& a, const Pose& b, double alpha) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  Pose T = Pose::Identity();
  T.linear() = qa.slerp(alpha, qb).normalized().toRotationMatrix();
  T.translation() = (1.0 - alpha) * a.translation() + alpha * b.translation();
  return T;
}

Eigen::Vector3d euler_rpy(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), hypot(R(0,0), R(1,0)) = cos(pitch).
  // atan2 keeps pitch well conditioned near +-90 degrees, where asin is not.
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch > 1e-9) {
    return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
  }
  // Gimbal lock: only yaw - roll (pitch +90) or yaw + roll (pitch -90) is defined; put it into yaw.
  return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
}

Eigen::Matrix3d from_euler_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Pose from_3x4(const double* m) {
  Pose T = Pose::Identity();
  Eigen::Matrix3d R;
  R << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  T.linear() = R;
  T.translation() = Eigen::Vector3d(m[3], m[7], m[11]);
  return T;
}

void to_3x4(const Pose& T, double* m) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[4 * r + c] = T.linear()(r, c);
    m[4 * r + 3] = T.translation()(r);
  }
}

}  // namespace sb::geom
