#include "calibration/pose_statistics.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>

namespace lapsurgie::calibration::detail {

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

Eigen::Isometry3d mean_pose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  if (poses.empty()) return mean;
  Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  for (const auto& pose : poses) {
    const Eigen::Vector4d q = Eigen::Quaterniond(pose.linear()).normalized().coeffs();
    scatter += q * q.transpose();
    translation += pose.translation();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(scatter);
  const Eigen::Vector4d largest = solver.eigenvectors().col(3);  // eigenvalues ascend
  mean.linear() = Eigen::Quaterniond(largest(3), largest(0), largest(1), largest(2))
                      .normalized()
                      .toRotationMatrix();
  mean.translation() = translation / static_cast<double>(poses.size());
  return mean;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  if (values.size() % 2 == 1) return *middle;
  const double upper = *middle;
  const double lower = *std::max_element(values.begin(), middle);
  return (lower + upper) / 2.0;
}

Eigen::Isometry3d median_pose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Isometry3d centre = Eigen::Isometry3d::Identity();
  if (poses.empty()) return centre;
  const Eigen::Quaterniond reference(poses.front().linear());
  std::array<std::vector<double>, 7> components;
  for (const auto& pose : poses) {
    Eigen::Quaterniond q(pose.linear());
    if (q.dot(reference) < 0.0) q.coeffs() *= -1.0;  // q and −q are one rotation
    for (int i = 0; i < 4; ++i) components[static_cast<std::size_t>(i)].push_back(q.coeffs()(i));
    for (int i = 0; i < 3; ++i) components[static_cast<std::size_t>(4 + i)].push_back(pose.translation()(i));
  }
  Eigen::Vector4d q;
  for (int i = 0; i < 4; ++i) q(i) = median(components[static_cast<std::size_t>(i)]);
  centre.linear() = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized().toRotationMatrix();
  for (int i = 0; i < 3; ++i) centre.translation()(i) = median(components[static_cast<std::size_t>(4 + i)]);
  return centre;
}

double rotation_range(const std::vector<Eigen::Isometry3d>& poses) {
  double range = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      range = std::max(range, angle_between(poses[i].linear(), poses[j].linear()));
    }
  }
  return range;
}

double image_coverage(const std::vector<Eigen::Vector2d>& pixels, int width, int height) {
  constexpr int kColumns = 8;
  constexpr int kRows = 6;
  if (width <= 0 || height <= 0) return 0.0;
  std::array<bool, kColumns * kRows> held{};
  for (const auto& p : pixels) {
    if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() < width && p.y() < height)) continue;
    const int column = std::min(kColumns - 1, static_cast<int>(p.x() * kColumns / width));
    const int row = std::min(kRows - 1, static_cast<int>(p.y() * kRows / height));
    held[static_cast<std::size_t>(row * kColumns + column)] = true;
  }
  return static_cast<double>(std::count(held.begin(), held.end(), true)) / (kColumns * kRows);
}

}  // namespace lapsurgie::calibration::detail
