// The console's calibration files (core calibration): byte 0 picks the
// kind, 0 intrinsics, 1 rcm, 2 registration (what is accepted must read
// back from its own file form), 3 a calibration set: the rest split at the
// first NUL into rcm.json and registration.json, written to a scratch
// directory and judged by load_calibration_set as the console does.
#include "fuzz_common.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"

namespace {

namespace calibration = lapsurgie::calibration;
using lapsurgie::fuzz::check;

constexpr calibration::UnixMillis kNow = 1772359200250 + 3600 * 1000;  // an hour after the fixtures' time

void calibration_set(std::string_view text) {
  const auto nul = text.find('\0');
  const std::string_view rcm = text.substr(0, nul);
  const std::string_view registration = nul == std::string_view::npos ? std::string_view{} : text.substr(nul + 1);
  const auto& dir = lapsurgie::fuzz::scratch_dir();
  lapsurgie::fuzz::write_file(calibration::rcm_file(dir), rcm);
  std::error_code ignored;
  if (nul == std::string_view::npos) {
    std::filesystem::remove(calibration::registration_file(dir), ignored);
  } else {
    lapsurgie::fuzz::write_file(calibration::registration_file(dir), registration);
  }
  const auto set = calibration::load_calibration_set(dir, kNow, 24.0 * 3600.0);
  check(set.rcm.has_value() == set.rcm_status.valid, "rcm present iff valid");
  check(set.registration.has_value() == set.registration_status.valid, "registration present iff valid");
  for (const auto arm : lapsurgie::teleop::kArms) (void)calibration::expired_rcm_calibration(set, arm);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 4, in)) return 0;
  const auto text = lapsurgie::fuzz::as_text(in.data, in.size);
  switch (in.kind) {
    case 0:
      if (auto r = calibration::parse_intrinsics_file(text, "fuzz-intrinsics.json")) {
        check(static_cast<bool>(calibration::parse_intrinsics_file(calibration::intrinsics_to_json(*r), "rt")),
              "accepted intrinsics do not read back");
      }
      break;
    case 1:
      if (auto r = calibration::parse_rcm_file(text, "fuzz-rcm.json")) {
        check(static_cast<bool>(calibration::parse_rcm_file(calibration::rcm_to_json(*r), "rt")),
              "an accepted rcm file does not read back");
      }
      break;
    case 2:
      if (auto r = calibration::parse_registration_file(text, "fuzz-registration.json")) {
        check(static_cast<bool>(calibration::parse_registration_file(calibration::registration_to_json(*r), "rt")),
              "an accepted registration does not read back");
      }
      break;
    default:
      calibration_set(text);
      break;
  }
  return 0;
}
