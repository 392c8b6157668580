#include "calibration_target_faces.hpp"

#include <cmath>

#include "lapsurgie/sim/calibration_targets.hpp"

namespace lapsurgie::sim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr Rgb kPaper{240.0, 240.0, 236.0};
constexpr Rgb kInk{18.0, 18.0, 20.0};
constexpr Rgb kLid{196.0, 188.0, 170.0};
constexpr Rgb kPortDisk{45.0, 40.0, 38.0};
constexpr Rgb kOuterWall{120.0, 112.0, 100.0};
constexpr Rgb kPlateBack{90.0, 90.0, 95.0};
constexpr Rgb kHand{60.0, 62.0, 70.0};
constexpr Rgb kHandle{150.0, 150.0, 150.0};
constexpr int kPortSides = 16;
constexpr double kPlateThickness = 0.001;  // m, behind the printed face

enum Level : std::uint8_t { kQuiet = 1, kSquare = 1, kMarkerInk = 2, kMarkerPaper = 3 };

PrintedPatch quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                  const Eigen::Vector3d& d, const Rgb& albedo, std::uint8_t level) {
  PrintedPatch patch;
  patch.sheet_p[0] = a.head<2>();
  patch.sheet_p[1] = b.head<2>();
  patch.sheet_p[2] = c.head<2>();
  patch.sheet_p[3] = d.head<2>();
  patch.count = 4;
  patch.albedo = albedo;
  patch.decal = level;
  return patch;
}

// A marker from its four corners (OpenCV's order): the black square, then
// each row's runs of white cells (fewer polygons than one per cell).
void print_marker(PrintedSheet& out, const std::array<Eigen::Vector3d, 4>& c,
                  std::string_view dictionary, int id) {
  const MarkerCells cells = marker_cells(dictionary, id);
  if (cells.side == 0) return;
  out.push_back(quad(c[0], c[1], c[2], c[3], kInk, kMarkerInk));
  const Eigen::Vector3d across = (c[1] - c[0]) / cells.side;
  const Eigen::Vector3d down = (c[3] - c[0]) / cells.side;
  const auto at = [&](double row, double column) { return c[0] + across * column + down * row; };
  for (int r = 1; r + 1 < cells.side; ++r) {
    for (int col = 1; col + 1 < cells.side;) {
      if (cells.ink(r, col)) {
        ++col;
        continue;
      }
      int end = col;
      while (end + 1 < cells.side - 1 && !cells.ink(r, end + 1)) ++end;
      out.push_back(quad(at(r, col), at(r, end + 1), at(r + 1, end + 1), at(r + 1, col), kPaper,
                         kMarkerPaper));
      col = end + 1;
    }
  }
}

}  // namespace

PrintedSheet print_trainer_board(const calibration::TrainerBoardSpec& board) {
  PrintedSheet out;
  for (const calibration::BoardMarker& marker : board.markers) {
    const std::array<Eigen::Vector3d, 4> c = marker_corners(marker);
    const Eigen::Vector3d centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
    const double grow = 1.0 + 2.0 * kQuietZoneCells / (marker_cells(board.dictionary, marker.id).side);
    const auto out_by = [&](const Eigen::Vector3d& p) { return centre + (p - centre) * grow; };
    out.push_back(quad(out_by(c[0]), out_by(c[1]), out_by(c[2]), out_by(c[3]), kPaper, kQuiet));
    print_marker(out, c, board.dictionary, marker.id);
  }
  for (const Eigen::Vector3d& port : board.board_p_port) {
    PrintedPatch disk;
    disk.count = kPortSides;
    disk.albedo = kPortDisk;
    disk.decal = kQuiet;
    for (int i = 0; i < kPortSides; ++i) {
      const double angle = 2.0 * kPi * i / kPortSides;
      disk.sheet_p[static_cast<std::size_t>(i)] =
          port.head<2>() + 0.5 * kPortDiskDiameter * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    out.push_back(disk);
  }
  return out;
}

PrintedSheet print_charuco_board(const calibration::CharucoBoardSpec& board) {
  PrintedSheet out;
  const double s = board.square_length;
  for (const Eigen::Vector2d& low : charuco_black_squares(board)) {
    const Eigen::Vector3d p(low.x(), low.y(), 0.0);
    out.push_back(quad(p, p + Eigen::Vector3d(s, 0, 0), p + Eigen::Vector3d(s, s, 0),
                       p + Eigen::Vector3d(0, s, 0), kInk, kSquare));
  }
  for (const PrintedMarker& marker : charuco_markers(board)) {
    print_marker(out, marker.board_p_corners, board.dictionary, marker.id);
  }
  return out;
}

void add_print(FaceBuilder& builder, int sheet, const Eigen::Isometry3d& base_T_sheet,
               const PrintedSheet& print) {
  std::array<Eigen::Vector3d, kMaxFaceVertices> base_p;
  for (const PrintedPatch& patch : print) {
    for (int i = 0; i < patch.count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      base_p[k] = base_T_sheet * Eigen::Vector3d(patch.sheet_p[k].x(), patch.sheet_p[k].y(), 0.0);
    }
    builder.decal(base_p.data(), patch.count, sheet, patch.decal, patch.albedo);
  }
}

void add_box_exterior(FaceBuilder& builder, const TrainerBox& box, const PrintedSheet& lid_print) {
  const Eigen::Vector3d& size = box.size;
  const Eigen::Vector3d top = box.base_p_top_center;
  const Eigen::Vector3d low(top.x() - 0.5 * size.x(), top.y() - 0.5 * size.y(), box.floor_z());
  const Eigen::Vector3d dx(size.x(), 0.0, 0.0);
  const Eigen::Vector3d dy(0.0, size.y(), 0.0);
  const Eigen::Vector3d dz(0.0, 0.0, size.z());
  // Outer walls, normals outwards; the convex box's visible faces never overlap.
  builder.quad(low, low + dz, low + dy + dz, low + dy, -Eigen::Vector3d::UnitX(), kOuterWall,
               Layer::box);
  builder.quad(low + dx, low + dx + dy, low + dx + dy + dz, low + dx + dz, Eigen::Vector3d::UnitX(),
               kOuterWall, Layer::box);
  builder.quad(low, low + dx, low + dx + dz, low + dz, -Eigen::Vector3d::UnitY(), kOuterWall,
               Layer::box);
  builder.quad(low + dy, low + dy + dz, low + dx + dy + dz, low + dx + dy, Eigen::Vector3d::UnitY(),
               kOuterWall, Layer::box);
  const Eigen::Vector3d lid = low + dz;
  const int sheet = builder.quad(lid, lid + dx, lid + dx + dy, lid + dy, Eigen::Vector3d::UnitZ(),
                                 kLid, Layer::box);
  builder.face(sheet).anchor = sheet;
  add_print(builder, sheet, box.base_T_board, lid_print);
}

void add_tip_target(FaceBuilder& builder, const Eigen::Isometry3d& base_T_target,
                    const calibration::CharucoBoardSpec& board, const PrintedSheet& print) {
  const double m = kTipTargetMargin;
  const double w = board.squares_x * board.square_length;
  const double h = board.squares_y * board.square_length;
  const auto at = [&](double x, double y, double z) {
    return base_T_target * Eigen::Vector3d(x, y, z);
  };
  const Eigen::Vector3d face = charuco_printed_side(board);
  const Eigen::Vector3d normal = base_T_target.linear() * face;
  const int sheet = builder.quad(at(-m, -m, 0), at(w + m, -m, 0), at(w + m, h + m, 0),
                                 at(-m, h + m, 0), normal, kPaper, Layer::object);
  builder.face(sheet).anchor = sheet;
  add_print(builder, sheet, base_T_target, print);
  const double t = -kPlateThickness * face.z();
  builder.quad(at(-m, -m, t), at(-m, h + m, t), at(w + m, h + m, t), at(w + m, -m, t), -normal,
               kPlateBack, Layer::object);
}

void add_hand(FaceBuilder& builder, const ArmScene& arm) {
  builder.cuboid(arm.base_T_ee.translation(), arm.base_T_ee.linear(),
                 Eigen::Vector3d(0.035, 0.025, 0.03), kHand);
  const Eigen::Vector3d h2 = arm.base_T_shaft.translation();
  if ((h2 - arm.base_T_ee.translation()).norm() > 1e-3) {
    builder.cylinder(arm.base_T_ee.translation(), h2, 0.007, 10, kHandle, false, true);
  }
}

std::size_t print_face_count(const PrintedSheet& print) { return print.size() + 8; }

}  // namespace lapsurgie::sim::render
