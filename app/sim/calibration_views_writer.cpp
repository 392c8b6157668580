#include "calibration_views_writer.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/sim/calibration_targets.hpp"
#include "lapsurgie/sim/calibration_views.hpp"
#include "lapsurgie/sim/endoscope_renderer.hpp"

namespace lapsurgie::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr int kRcmViews = 12;
constexpr int kMinRegistrationViews = 12;
constexpr int kMinIntrinsicsViews = 20;
constexpr std::uint32_t kRcmSeed = 7001;
constexpr std::uint32_t kRegistrationSeed = 7101;
constexpr std::uint32_t kIntrinsicsSeed = 7201;

Expected<bool> write_text(const fs::path& file, std::string_view text) {
  if (auto written = io::write_file_atomically(file, text); !written) return written.error();
  return true;
}

ordered_json point_json(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// Renders scenes with one renderer and writes their noisy left eyes.
class ViewWriter {
 public:
  ViewWriter(const sim::StereoCamera& camera, const sim::RenderContent& content)
      : renderer_(camera, {}, content), image_(renderer_.image_width(), renderer_.image_height()) {}

  Expected<bool> write(const sim::SceneSnapshot& scene, const fs::path& file, std::uint32_t seed) {
    const auto start = std::chrono::steady_clock::now();
    if (!renderer_.render(scene, image_.view())) return Error{file.string() + ": nothing to render"};
    render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count();
    const video::I420View v = image_.view();
    const cv::Mat left(v.height, renderer_.camera().eye_width, CV_8UC1, v.y,
                       static_cast<std::size_t>(v.y_stride));
    cv::Mat noisy;
    left.convertTo(noisy, CV_32F);
    cv::Mat noise(noisy.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, kCalibrationViewNoiseSigma);
    noisy += noise;
    noisy.convertTo(noisy, CV_8U);  // rounds and saturates
    // Encoded here and written like the JSON files: whole or not at all.
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", noisy, png)) return Error{file.string() + ": could not be encoded as PNG"};
    return write_text(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
  [[nodiscard]] double last_render_ms() const { return render_ms_; }

 private:
  sim::EndoscopeRenderer renderer_;
  sim::I420Image image_;
  double render_ms_ = 0.0;
};

std::string numbered(const char* stem, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%s-%02zu.png", stem, index);
  return name;
}

Expected<bool> write_rcm(const fs::path& dir, const sim::TrainerBox& box,
                         const sim::CalibrationScenes& scenes, std::ostringstream& summary) {
  const sim::CalibrationCamera& camera = box.calibration_camera;
  ViewWriter writer(camera.camera, {sim::Viewpoint::calibration_camera, false});
  ordered_json seeds = ordered_json::array();
  for (int i = 0; i < kRcmViews; ++i) {
    const std::uint32_t seed = kRcmSeed + static_cast<std::uint32_t>(i);
    auto written = writer.write(scenes.neutral(), dir / numbered("view", static_cast<std::size_t>(i)), seed);
    if (!written) return written;
    seeds.push_back(seed);
  }
  ordered_json pose = {{"base_T_cam", io::pose_to_json(camera.base_T_cam)}};
  ordered_json truth = {
      {"note", "what the simulator rendered: the ports in the base frame (m), the trainer "
               "board's pose; left eye, Gaussian noise of sigma grey levels with these seeds"},
      {"ports", {{"left", point_json(box.port(teleop::Arm::left))},
                 {"right", point_json(box.port(teleop::Arm::right))}}},
      {"base_T_board", io::pose_to_json(box.base_T_board)},
      {"board", sim::simulated_trainer_board().source},
      {"noise_sigma", kCalibrationViewNoiseSigma},
      {"seeds", seeds}};
  for (const auto& [name, text] :
       {std::pair{"camera-pose.json", pose.dump(2) + "\n"},
        std::pair{"camera.json", sim::stereo_camera_to_json(camera.camera, "calibration camera")},
        std::pair{"truth.json", truth.dump(2) + "\n"}}) {
    auto written = write_text(dir / name, text);
    if (!written) return written;
  }
  summary << "rcm: " << kRcmViews << " views (render " << writer.last_render_ms() << " ms)";
  return true;
}

Expected<bool> write_endoscope_views(const fs::path& dir, const char* stem,
                                     const std::vector<sim::PosedScene>& posed,
                                     const sim::StereoCamera& endoscope, std::uint32_t first_seed,
                                     std::string* poses_jsonl) {
  ViewWriter writer(endoscope, {sim::Viewpoint::endoscope, true});
  for (std::size_t i = 0; i < posed.size(); ++i) {
    const std::string name = numbered(stem, i);
    auto written = writer.write(posed[i].scene, dir / name, first_seed + static_cast<std::uint32_t>(i));
    if (!written) return written;
    if (poses_jsonl != nullptr) {
      const ordered_json line = {{"image", name},
                                 {"base_T_gripper", io::pose_to_json(posed[i].base_T_gripper)}};
      *poses_jsonl += line.dump() + "\n";
    }
  }
  return write_text(dir / "camera.json", sim::stereo_camera_to_json(endoscope, "endoscope"));
}

}  // namespace

Expected<std::string> write_calibration_views(const fs::path& directory, const sim::TrainerBox& box,
                                              const kinematics::InstrumentProfile& profile,
                                              const sim::StereoCamera& endoscope) {
  std::error_code error;
  for (const char* sub : {"rcm", "registration", "intrinsics"}) {
    fs::create_directories(directory / sub, error);
    if (error) return Error{(directory / sub).string() + ": cannot be created (" + error.message() + ")"};
  }
  const auto shared = std::make_shared<const sim::TrainerBox>(box);
  auto scenes = sim::CalibrationScenes::create(shared, profile);
  if (!scenes) return scenes.error();
  std::ostringstream summary;
  summary.setf(std::ios::fixed);
  summary.precision(1);
  if (auto written = write_rcm(directory / "rcm", box, scenes.value(), summary); !written) {
    return written.error();
  }

  const auto registration = scenes->right_arm_at(sim::registration_tip_targets(box));
  if (static_cast<int>(registration.size()) < kMinRegistrationViews) {
    return Error{"registration: only " + std::to_string(registration.size()) +
                 " of the right arm's tip poses are reachable with status ok (" +
                 std::to_string(kMinRegistrationViews) + " needed)"};
  }
  std::string poses;
  if (auto w = write_endoscope_views(directory / "registration", "pose", registration, endoscope,
                                     kRegistrationSeed, &poses);
      !w) {
    return w.error();
  }
  const ordered_json truth = {
      {"note", "what the simulator rendered: the endoscope's optical frame and the target on the "
               "right tip (its ChArUco board frame in the tip frame)"},
      {"base_T_cam", io::pose_to_json(box.base_T_cam)},
      {"gripper_T_target", io::pose_to_json(sim::tip_target_mount(box))},
      {"target", sim::simulated_tip_target().source},
      {"noise_sigma", kCalibrationViewNoiseSigma},
      {"first_seed", kRegistrationSeed}};
  for (const auto& [name, text] : {std::pair{"poses.jsonl", poses},
                                   std::pair{"truth.json", truth.dump(2) + "\n"}}) {
    auto written = write_text(directory / "registration" / name, text);
    if (!written) return written.error();
  }
  summary << ", registration: " << registration.size() << " poses";

  const auto intrinsics = scenes->right_arm_at(sim::intrinsics_tip_targets(box));
  if (static_cast<int>(intrinsics.size()) < kMinIntrinsicsViews) {
    return Error{"intrinsics: only " + std::to_string(intrinsics.size()) +
                 " target poses are reachable with status ok (" +
                 std::to_string(kMinIntrinsicsViews) + " needed)"};
  }
  if (auto w = write_endoscope_views(directory / "intrinsics", "view", intrinsics, endoscope,
                                     kIntrinsicsSeed, nullptr);
      !w) {
    return w.error();
  }
  summary << ", intrinsics: " << intrinsics.size() << " views";
  return summary.str();
}

}  // namespace lapsurgie::app
