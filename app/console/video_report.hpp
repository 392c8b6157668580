#pragma once
// The "video" block of the console's JSON report: what the source was, the
// figures measured where frames were shown (VideoStats) and the source's own
// counters and events. The headless and the window console write the same.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/video/video_stats.hpp"

namespace lapsurgie::app {

struct VideoReportInputs {
  std::string source;  ///< VideoPlan::describe()
  std::string pipeline;
  /// "decoded" (headless: a frame counts as shown when the source hands it
  /// on) or "on screen" (the window: after the view drew it).
  std::string presented_at;
  video::VideoSummary summary;
  devices::video::SourceCounters counters;
  std::vector<devices::video::SourceEvent> events;
  std::int64_t start_steady_ns = 0;  ///< event times are given from here
};

[[nodiscard]] nlohmann::json video_report_json(const VideoReportInputs& inputs);

}  // namespace lapsurgie::app
