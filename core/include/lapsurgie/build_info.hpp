#pragma once
// Versions of what core was built with and runs against, for --version and
// the console's About box (support needs to know exactly what is running).

#include <string>

namespace lapsurgie {

struct CoreBuildInfo {
  std::string project_version;
  std::string eigen_version;
  std::string ceres_version;
  std::string opencv_version;  ///< of the linked library, at run time
  std::string json_version;
};

CoreBuildInfo core_build_info();

/// One line: "LapSurgie 0.1.0 (Eigen 3.4.0, Ceres 2.1.0, OpenCV 4.6.0, nlohmann_json 3.11.2)".
std::string describe(const CoreBuildInfo& info);

}  // namespace lapsurgie
