#include "video_report.hpp"

namespace lapsurgie::app {
namespace {

nlohmann::json latency_ms(const video::LatencySummary& latency) {
  return {{"count", latency.count}, {"p50_ms", 1e3 * latency.p50}, {"p99_ms", 1e3 * latency.p99},
          {"max_ms", 1e3 * latency.max}};
}

}  // namespace

nlohmann::json video_report_json(const VideoReportInputs& inputs) {
  const video::VideoSummary& s = inputs.summary;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& event : inputs.events) {
    events.push_back({{"t", 1e-9 * static_cast<double>(event.steady_ns - inputs.start_steady_ns)},
                      {"kind", devices::video::to_string(event.kind)},
                      {"message", event.message}});
  }
  return {{"source", inputs.source},
          {"pipeline", inputs.pipeline},
          {"presented_at", inputs.presented_at},
          {"received", s.received},
          {"presented", s.presented},
          {"dropped", s.dropped},
          {"unstamped", s.unstamped},
          {"repeated", s.repeated},
          {"stamps_from_future", s.stamps_from_future},
          {"fps_last_second", s.fps},
          {"glass_to_glass", latency_ms(s.glass_to_glass)},
          {"console_added", latency_ms(s.console_added)},
          {"frozen_at_end", s.frozen},
          {"source_counters",
           {{"frames", inputs.counters.frames},
            {"stalls", inputs.counters.stalls},
            {"stale_frames", inputs.counters.stale_frames},
            {"losses", inputs.counters.losses},
            {"restarts", inputs.counters.restarts},
            {"format_changes", inputs.counters.format_changes},
            {"rtp_packets", inputs.counters.rtp_packets},
            {"srtp", inputs.counters.srtp},
            {"srtp_rejected_packets", inputs.counters.srtp_rejected_packets}}},
          {"events", events}};
}

}  // namespace lapsurgie::app
