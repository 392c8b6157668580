#pragma once
// Private to core/calibration: averages and spreads of poses and the image
// coverage of detected points.

#include <Eigen/Geometry>
#include <vector>

#include "lapsurgie/calibration/detection.hpp"

namespace lapsurgie::calibration::detail {

/// Angle of the rotation taking a to b, rad.
double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// The rotation mean (Markley's eigenvector of Σ q qᵀ) and the translation mean.
Eigen::Isometry3d mean_pose(const std::vector<Eigen::Isometry3d>& poses);

/// A robust centre: component-wise medians of the translations and of the
/// (sign-aligned) quaternions, the latter normalised.
Eigen::Isometry3d median_pose(const std::vector<Eigen::Isometry3d>& poses);

/// Largest angle between two of the rotations, rad.
double rotation_range(const std::vector<Eigen::Isometry3d>& poses);

double median(std::vector<double> values);

/// Fraction of the image's 8×6 cells holding at least one point.
double image_coverage(const std::vector<Eigen::Vector2d>& pixels, int width, int height);

}  // namespace lapsurgie::calibration::detail
