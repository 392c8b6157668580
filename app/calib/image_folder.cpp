#include "image_folder.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

namespace lapsurgie::calib_cli {
namespace {

bool is_image_name(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg" || extension == ".pgm";
}

}  // namespace

Expected<std::vector<std::filesystem::path>> list_images(const std::filesystem::path& directory) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    return Error{directory.string() + ": not a folder of images"};
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.is_regular_file(error) && is_image_name(entry.path())) files.push_back(entry.path());
  }
  if (error) return Error{directory.string() + ": cannot be listed: " + error.message()};
  if (files.empty()) return Error{directory.string() + ": holds no images (png, jpg, pgm)"};
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.filename() < b.filename(); });
  return files;
}

Expected<calibration::GrayImage> read_gray_image(const std::filesystem::path& file) {
  const cv::Mat pixels = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (pixels.empty() || pixels.type() != CV_8UC1) {
    return Error{file.string() + ": cannot be read as an image"};
  }
  calibration::GrayImage image;
  image.width = pixels.cols;
  image.height = pixels.rows;
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  for (int row = 0; row < pixels.rows; ++row) {
    std::copy_n(pixels.ptr<std::uint8_t>(row), image.width,
                image.pixels.begin() + static_cast<std::ptrdiff_t>(row) * image.width);
  }
  return image;
}

}  // namespace lapsurgie::calib_cli
