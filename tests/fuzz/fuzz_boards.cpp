// The calibration boards files (core calibration): byte 0 picks the kind,
// even = ChArUco target, odd = trainer-box lid board; the rest is the file.
#include "fuzz_common.hpp"
#include "lapsurgie/calibration/boards.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace calibration = lapsurgie::calibration;
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 2, in)) return 0;
  const auto text = lapsurgie::fuzz::as_text(in.data, in.size);
  if (in.kind == 0) {
    (void)calibration::parse_charuco_board(text, "fuzz-charuco.json");
  } else {
    (void)calibration::parse_trainer_board(text, "fuzz-board.json");
  }
  return 0;
}
