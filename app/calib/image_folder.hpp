#pragma once
// The images of a folder, in name order, as grey images (cv::imread).

#include <filesystem>
#include <string>
#include <vector>

#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::calib_cli {

/// The png, jpg/jpeg and pgm files of `directory` (not recursive), sorted by
/// name; refused when the folder is missing or holds none.
Expected<std::vector<std::filesystem::path>> list_images(const std::filesystem::path& directory);

/// The file as 8-bit grey (colour images converted), or why not.
Expected<calibration::GrayImage> read_gray_image(const std::filesystem::path& file);

}  // namespace lapsurgie::calib_cli
