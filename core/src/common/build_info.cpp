#include "lapsurgie/build_info.hpp"

#include <ceres/version.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

namespace lapsurgie {
namespace {

std::string dotted(int major, int minor, int patch) {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

}  // namespace

CoreBuildInfo core_build_info() {
  return CoreBuildInfo{
      LAPSURGIE_PROJECT_VERSION,
      dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION),
      CERES_VERSION_STRING,
      cv::getVersionString(),
      dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH),
  };
}

std::string describe(const CoreBuildInfo& info) {
  return "LapSurgie " + info.project_version + " (Eigen " + info.eigen_version + ", Ceres " +
         info.ceres_version + ", OpenCV " + info.opencv_version + ", nlohmann_json " +
         info.json_version + ")";
}

}  // namespace lapsurgie
