#pragma once
// What lapsurgie-calib prints: one JSON line per image, a summary line, and
// on a refusal the reason on stderr; then the result file, written atomically.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "lapsurgie/calibration/sessions.hpp"

namespace lapsurgie::calib_cli {

/// {"image", "verdict", "reason"?, "markers", "corners"} on stdout.
void print_frame(const std::string& image, const calibration::FrameCheck& check);

/// The summary line and, when `document` holds a result, the file written
/// to `out`; returns the exit code.
int finish(std::string_view kind, const calibration::SessionProgress& progress,
           const Expected<std::string>& document, const std::filesystem::path& out);

/// A bad argument or input file: the message on stderr; returns the exit code.
int bad_input(const std::string& message);

}  // namespace lapsurgie::calib_cli
