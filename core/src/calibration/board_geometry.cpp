// Where the targets' points are in their board frames (boards.hpp).
#include <cmath>

#include "lapsurgie/calibration/boards.hpp"

namespace lapsurgie::calibration {

// OpenCV 4.6's layout: corner id counts along x first, the corner (i, j)
// sits at ((i + 1)·s, (j + 1)·s) (checked against CharucoBoard::create in
// calibration_boards_test).
Eigen::Vector3d CharucoBoardSpec::corner(int id) const {
  const int per_row = squares_x - 1;
  const int column = id % per_row;
  const int row = id / per_row;
  return {(column + 1) * square_length, (row + 1) * square_length, 0.0};
}

std::array<Eigen::Vector3d, 4> BoardMarker::corners() const {
  const double half = size / 2.0;
  const Eigen::Rotation2Dd turn(rotation);
  const std::array<Eigen::Vector2d, 4> local{Eigen::Vector2d{-half, half}, Eigen::Vector2d{half, half},
                                             Eigen::Vector2d{half, -half},
                                             Eigen::Vector2d{-half, -half}};
  std::array<Eigen::Vector3d, 4> board_p{};
  for (std::size_t i = 0; i < local.size(); ++i) {
    const Eigen::Vector2d p = board_p_center + turn * local[i];
    board_p[i] = {p.x(), p.y(), 0.0};
  }
  return board_p;
}

const BoardMarker* TrainerBoardSpec::marker(int id) const {
  for (const auto& candidate : markers) {
    if (candidate.id == id) return &candidate;
  }
  return nullptr;
}

}  // namespace lapsurgie::calibration
