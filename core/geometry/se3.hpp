// Rigid transforms on Eigen: composition, inverse, exp/log on SE(3), interpolation and the Euler
// decomposition used in error reports. Poses are Eigen::Isometry3d mapping body to world
// coordinates (p_world = T * p_body); angles are radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sb::geom {

using Pose = Eigen::Isometry3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// a * b, re-orthonormalised so that long chains of compositions stay rigid.
Pose compose(const Pose& a, const Pose& b);

// Inverse of a rigid transform (R^T, -R^T t), exact rather than a general 4x4 inverse.
Pose inverse(const Pose& a);

// Relative transform from a to b: a^-1 * b.
Pose between(const Pose& a, const Pose& b);

// so(3) exponential (Rodrigues) and logarithm. log returns the rotation vector, |w| in [0, pi].
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w);
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R);

// SE(3) exponential and logarithm with the tangent ordered (rho, phi): translation part first,
// rotation vector last. exp(log(T)) == T.
Pose exp_se3(const Vector6d& xi);
Vector6d log_se3(const Pose& T);

// Angle of a rotation in radians, in [0, pi], robust near 0 and pi.
double rotation_angle(const Eigen::Matrix3d& R);

// Pose between a (alpha = 0) and b (alpha = 1): quaternion slerp for the rotation, linear
// interpolation for the translation (the convention of trajectory interpolation, not the SE(3)
// geodesic, so positions move on straight lines between samples).
Pose interpolate(const Pose& a, const Pose& b, double alpha);

// Roll, pitch, yaw (x, y, z) of R = Rz(yaw) * Ry(pitch) * Rx(roll). pitch in [-pi/2, pi/2].
Eigen::Vector3d euler_rpy(const Eigen::Matrix3d& R);
Eigen::Matrix3d from_euler_rpy(double roll, double pitch, double yaw);

// Pose from a row-major 3x4 matrix [R | t] (12 numbers), as stored by KITTI.
Pose from_3x4(const double* row_major12);
void to_3x4(const Pose& T, double* row_major12);

// Projects a near-rotation matrix onto SO(3) (SVD), for matrices read from text files.
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M);

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace sb::geom
