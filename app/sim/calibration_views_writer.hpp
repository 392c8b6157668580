#pragma once
// lapsurgie-sim --write-calibration-views DIR: the calibration images and
// the files lapsurgie-calib reads, rendered offline (no DDS) with known
// truth. Left eyes only, as grey PNG (the Y plane the wizards detect on),
// with seeded Gaussian sensor noise:
//   DIR/rcm/          12 calibration-camera views of the lid (view-00.png …),
//                     camera-pose.json {"base_T_cam": POSE}, camera.json (the
//                     calibration camera, stereo camera file), truth.json (ports, m)
//   DIR/registration/ endoscope views of the tip target through right-arm
//                     poses (pose-00.png …), poses.jsonl {"image", "base_T_gripper"},
//                     camera.json (the endoscope), truth.json (base_T_cam, gripper_T_target)
//   DIR/intrinsics/   endoscope views of the tip target across the image
//                     (view-00.png …), camera.json (the truth)

#include <filesystem>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::app {

inline constexpr double kCalibrationViewNoiseSigma = 2.0;  ///< grey levels

/// Writes everything; returns what was written, for people ("rcm: 12 views, …").
Expected<std::string> write_calibration_views(const std::filesystem::path& directory,
                                              const sim::TrainerBox& box,
                                              const kinematics::InstrumentProfile& profile,
                                              const sim::StereoCamera& endoscope);

}  // namespace lapsurgie::app
