#include "core/metrics/umeyama.hpp"

#include <Eigen/SVD>
#include <stdexcept>
#include <string>

namespace sb::metrics {

Alignment umeyama_alignment(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                            bool with_scale) {
  if (source.cols() != target.cols()) {
    throw std::invalid_argument("umeyama_alignment: " + std::to_string(source.cols()) +
                                " source points but " + std::to_string(target.cols()) +
                                " target points; expected corresponding columns");
  }
  if (source.cols() == 0) throw std::invalid_argument("umeyama_alignment: no points to align");
  const double n = static_cast<double>(source.cols());

  // Means, eqs. (34) and (35).
  const Eigen::Vector3d mu_x = source.rowwise().mean();
  const Eigen::Vector3d mu_y = target.rowwise().mean();
  const Eigen::Matrix3Xd x = source.colwise() - mu_x;
  const Eigen::Matrix3Xd y = target.colwise() - mu_y;

  // Variance of the source, eq. (36), and covariance Sigma_xy = 1/n sum (y_i - mu_y)(x_i - mu_x)^T,
  // eq. (38).
  const double sigma_x2 = x.squaredNorm() / n;
  const Eigen::Matrix3d sigma_xy = y * x.transpose() / n;

  // Sigma_xy = U D V^T. S = diag(1, 1, -1) when det(U) det(V) < 0, else I: eq. (39) (for full rank,
  // the sign of det(Sigma_xy)) and eq. (43) (rank 2). This keeps R a rotation instead of a
  // reflection.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  Eigen::Vector3d S = Eigen::Vector3d::Ones();
  if (U.determinant() * V.determinant() < 0.0) S(2) = -1.0;

  // R = U S V^T, eq. (40).
  const Eigen::Matrix3d R = U * S.asDiagonal() * V.transpose();

  // c = tr(D S) / sigma_x^2, eq. (42).
  double c = 1.0;
  if (with_scale) {
    if (!(sigma_x2 > 0.0)) {
      throw std::invalid_argument(
          "umeyama_alignment: all source points coincide, so the scale is undefined; align without "
          "scale");
    }
    c = svd.singularValues().dot(S) / sigma_x2;
  }

  // t = mu_y - c R mu_x, eq. (41).
  Alignment a;
  a.transform.linear() = R;
  a.transform.translation() = mu_y - c * R * mu_x;
  a.scale = c;
  return a;
}

}  // namespace sb::metrics
