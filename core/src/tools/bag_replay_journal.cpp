// How the loop of a recording was set up, from its journal (docs/recording.md
// "Journal"): the configuration in use and the calibrations posted.
#include <cmath>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/tools/bag_replay.hpp"

namespace lapsurgie::tools {
namespace {

using recording::JournalEntry;
using recording::JournalKind;

std::string where(const JournalEntry& entry) {
  return "journal entry '" + entry.name + "' (wall_ns " + std::to_string(entry.wall_ns) + ")";
}

Expected<std::array<double, 3>> vector3(const JournalEntry& entry, const char* key) {
  const auto it = entry.detail.find(key);
  if (it == entry.detail.end() || !it->is_array() || it->size() != 3) {
    return Error{where(entry) + ": detail." + key + " must be an array of 3 numbers"};
  }
  std::array<double, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(*it)[k].is_number() || !std::isfinite((*it)[k].get<double>())) {
      return Error{where(entry) + ": detail." + key + " must be an array of 3 finite numbers"};
    }
    out[k] = (*it)[k].get<double>();
  }
  return out;
}

bool flag(const JournalEntry& entry, const char* key) {
  const auto it = entry.detail.find(key);
  return it != entry.detail.end() && it->is_boolean() && it->get<bool>();
}

Expected<teleop::RcmCalibration> rcm_calibration(const JournalEntry& entry) {
  teleop::RcmCalibration calibration;
  calibration.valid = flag(entry, "valid");
  calibration.expired = flag(entry, "expired");
  if (const auto it = entry.detail.find("reason"); it != entry.detail.end() && it->is_string()) {
    calibration.reason = it->get<std::string>();
  }
  if (entry.detail.contains("base_p_rcm") || calibration.valid || calibration.expired) {
    const auto p = vector3(entry, "base_p_rcm");
    if (!p) return p.error();
    calibration.base_p_rcm = Eigen::Vector3d((*p)[0], (*p)[1], (*p)[2]);
  }
  return calibration;
}

Expected<Eigen::Isometry3d> base_T_cam(const JournalEntry& entry) {
  const auto p = vector3(entry, "position");
  if (!p) return p.error();
  const auto it = entry.detail.find("quaternion_xyzw");
  if (it == entry.detail.end() || !it->is_array() || it->size() != 4) {
    return Error{where(entry) + ": detail.quaternion_xyzw must be an array of 4 numbers"};
  }
  std::array<double, 4> q{};
  for (std::size_t k = 0; k < 4; ++k) {
    if (!(*it)[k].is_number()) return Error{where(entry) + ": detail.quaternion_xyzw must hold numbers"};
    q[k] = (*it)[k].get<double>();
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6) {
    return Error{where(entry) + ": detail.quaternion_xyzw must be a unit quaternion"};
  }
  return teleop::load_pose(*p, q);
}

/// The config_in_use entry's configuration, rate and video hold.
Expected<void> read_config(const JournalEntry& entry, const std::optional<teleop::TeleopConfig>& config_override,
                           BagReplaySetup& setup) {
  const nlohmann::json& detail = entry.detail;
  if (config_override) {
    setup.config = *config_override;
  } else {
    const auto text = detail.find("text");
    if (text == detail.end() || !text->is_string()) return Error{where(entry) + ": detail.text must be a string"};
    const std::string source = detail.value("source", std::string("journal"));
    const std::string base_dir = detail.contains("base_dir") && detail["base_dir"].is_string()
                                     ? detail["base_dir"].get<std::string>() : std::string();
    auto parsed = teleop::parse_config(text->get<std::string>(), source, base_dir);
    if (!parsed) return Error{where(entry) + ": " + parsed.error().message};
    setup.config = std::move(parsed).value();
  }
  if (const auto rate = detail.find("loop_rate_hz"); rate != detail.end()) {
    if (!rate->is_number() || !(rate->get<double>() > 0.0)) {
      return Error{where(entry) + ": detail.loop_rate_hz must be a positive number"};
    }
    setup.config.loop_rate = rate->get<double>();
  }
  if (const auto hold = detail.find("video_hold_after_s"); hold != detail.end()) {
    if (hold->is_null()) {
      setup.video_hold_after.reset();
    } else if (hold->is_number() && hold->get<double>() > 0.0) {
      setup.video_hold_after = hold->get<double>();
    } else {
      return Error{where(entry) + ": detail.video_hold_after_s must be a positive number or null"};
    }
  }
  return {};
}

}  // namespace

Expected<BagReplaySetup> setup_from_journal(const std::vector<JournalEntry>& journal,
                                            const std::optional<teleop::TeleopConfig>& config_override) {
  BagReplaySetup setup;
  const JournalEntry* config_entry = nullptr;
  for (const JournalEntry& entry : journal) {
    if (entry.kind == JournalKind::config && entry.name == "config_in_use") {
      if (!config_entry) {
        config_entry = &entry;
      } else if (entry.detail.value("text", std::string()) != config_entry->detail.value("text", std::string())) {
        setup.warnings.push_back(where(entry) + ": a second, different configuration; the replay uses the first");
      }
    }
  }
  if (config_entry) {
    if (auto read = read_config(*config_entry, config_override, setup); !read) return read.error();
  } else if (config_override) {
    setup.config = *config_override;
    const auto& video = setup.config.video;
    if (video.enabled && video.hold_when_lost) setup.video_hold_after = video.hold_after;
    setup.warnings.push_back("the journal has no config_in_use entry: the rate and video hold are the given file's");
  } else {
    return Error{"the journal has no config_in_use entry (kind config): give the configuration with --config"};
  }

  for (const JournalEntry& entry : journal) {
    if (entry.kind != JournalKind::calibration) continue;
    const bool before_start = flag(entry, "before_start");
    if (entry.name == "rcm_calibration") {
      const auto arm = teleop::arm_from_string(entry.arm);
      if (!arm) return Error{where(entry) + ": arm must be \"left\" or \"right\", not '" + entry.arm + "'"};
      auto calibration = rcm_calibration(entry);
      if (!calibration) return calibration.error();
      if (before_start) {
        setup.rcm_before_start[teleop::index_of(*arm)] = std::move(calibration).value();
      } else {
        setup.rcm_changes.push_back(RcmChange{*arm, entry.loop_t, std::move(calibration).value()});
      }
    } else if (entry.name == "base_T_cam" && before_start) {
      // Later registrations travel in the cycles' inputs themselves.
      auto pose = base_T_cam(entry);
      if (!pose) return pose.error();
      setup.base_T_cam_before_start = *pose;
    }
  }
  return setup;
}

}  // namespace lapsurgie::tools
