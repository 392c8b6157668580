#include "lapsurgie/video/video_config.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "../io/json_rules.hpp"

namespace lapsurgie::video {
namespace {

using io::rules::got;
using io::rules::integer;
using io::rules::number_in;
using io::rules::text;

using nlohmann::json;
using io::rules::check_object;
using io::rules::describe;
using io::rules::join;
using io::rules::refuse;

constexpr SourceKind kKinds[] = {SourceKind::test_pattern, SourceKind::v4l2_pair,
                                 SourceKind::v4l2_side_by_side, SourceKind::rtp_h264,
                                 SourceKind::simulator};


// The names of the appsink elements of a gst-launch description.
std::set<std::string> appsink_names(const std::string& description) {
  std::set<std::string> names;
  std::size_t start = 0;
  while (start <= description.size()) {
    const std::size_t end = std::min(description.find('!', start), description.size());
    const std::string element = description.substr(start, end - start);
    const std::size_t factory = element.find_first_not_of(" \t\n");
    if (factory != std::string::npos && element.compare(factory, 8, "appsink ") == 0) {
      const std::size_t name = element.find("name=");
      if (name != std::string::npos) {
        std::size_t from = name + 5;
        if (from < element.size() && (element[from] == '"' || element[from] == '\'')) ++from;
        const std::size_t to = element.find_first_of(" \t\n\"'", from);
        names.insert(element.substr(from, to == std::string::npos ? std::string::npos : to - from));
      }
    }
    start = end + 1;
  }
  return names;
}

}  // namespace

std::string_view to_string(SourceKind kind) {
  switch (kind) {
    case SourceKind::test_pattern: return "test_pattern";
    case SourceKind::v4l2_pair: return "v4l2_pair";
    case SourceKind::v4l2_side_by_side: return "v4l2_side_by_side";
    case SourceKind::rtp_h264: return "rtp_h264";
    case SourceKind::simulator: return "simulator";
  }
  return "unknown";
}

std::optional<SourceKind> source_kind_from_string(std::string_view text) {
  for (SourceKind kind : kKinds) {
    if (text == to_string(kind)) return kind;
  }
  return std::nullopt;
}

std::string find_srtp_violation(const VideoSourceConfig& source) {
  if (source.srtp && source.srtp_key_file.empty()) {
    return "srtp_key_file: required when srtp is true (a file of 60 hex digits, mode 0600; the console's "
           "--security KEYSTORE supplies KEYSTORE/video/srtp.key instead)";
  }
  if (!source.srtp && !source.srtp_key_file.empty()) {
    return "srtp_key_file: only with srtp true (the stream would be received without SRTP)";
  }
  return {};
}

VideoConfig read_video_config(const json& object, const std::string& path) {
  check_object(object, path, {},
               {"source", "enabled", "eye_width", "eye_height", "fps", "left_device", "right_device",
                "device", "address", "port", "pipeline", "stall_timeout_ms", "restart_interval_ms",
                "hold_after_ms", "hold_when_lost", "srtp", "srtp_key_file"});
  VideoConfig out;
  VideoSourceConfig& source = out.source;
  if (object.contains("source")) {
    std::string kinds;
    for (SourceKind kind : kKinds) kinds += (kinds.empty() ? "\"" : ", \"") + std::string(to_string(kind)) + "\"";
    const json& value = object.at("source");
    const auto kind = value.is_string() ? source_kind_from_string(value.get<std::string>()) : std::nullopt;
    if (!kind) {
      refuse(join(path, "source"), "must be one of " + kinds + " (got " +
                                       (value.is_string() ? "\"" + value.get<std::string>() + "\"" : got(value)) + ")");
    }
    source.kind = *kind;
  }
  if (object.contains("enabled")) {
    if (!object.at("enabled").is_boolean()) {
      refuse(join(path, "enabled"), "must be true or false (got " + got(object.at("enabled")) + ")");
    }
    out.enabled = object.at("enabled").get<bool>();
  }
  if (object.contains("hold_when_lost")) {
    if (!object.at("hold_when_lost").is_boolean()) {
      refuse(join(path, "hold_when_lost"), "must be true or false (got " + got(object.at("hold_when_lost")) + ")");
    }
    out.hold_when_lost = object.at("hold_when_lost").get<bool>();
  }
  if (object.contains("hold_after_ms")) {
    // Shorter than a few frames would hold on jitter; longer than 2 s is not a
    // surgeon seeing what the instruments do.
    out.hold_after = 1e-3 * number_in(object, path, "hold_after_ms", 50.0, 2000.0, false, "ms");
  }
  if (object.contains("eye_width")) source.eye_width = integer(object, path, "eye_width", 64, 4096, true);
  if (object.contains("eye_height")) source.eye_height = integer(object, path, "eye_height", 64, 4096, true);
  if (object.contains("fps")) source.fps = number_in(object, path, "fps", 0.0, 240.0, true, "frames/s");
  if (object.contains("left_device")) {
    source.left_device = text(object, path, "left_device", false, "the left camera's V4L2 device");
  }
  if (object.contains("right_device")) {
    source.right_device = text(object, path, "right_device", false, "the right camera's V4L2 device");
  }
  if (object.contains("device")) {
    source.device = text(object, path, "device", false, "the side-by-side V4L2 device");
  }
  if (source.kind == SourceKind::v4l2_pair && source.left_device == source.right_device) {
    refuse(join(path, "right_device"), "must differ from left_device (got \"" + source.right_device + "\" for both)");
  }
  if (object.contains("address")) {
    source.address = text(object, path, "address", false, "the address to receive on, or a multicast group");
  }
  if (object.contains("port")) source.port = integer(object, path, "port", 1, 65535);
  if (object.contains("srtp")) {
    if (!object.at("srtp").is_boolean()) {
      refuse(join(path, "srtp"), "must be true or false (got " + got(object.at("srtp")) + ")");
    }
    source.srtp = object.at("srtp").get<bool>();
  }
  if (object.contains("srtp_key_file")) {
    source.srtp_key_file = text(object, path, "srtp_key_file", false, "the SRTP key file (60 hex digits, mode 0600)");
  }
  if (const std::string why = find_srtp_violation(source); !why.empty()) {
    const std::string key = why.substr(0, why.find(':'));
    refuse(join(path, key), why.substr(why.find(':') + 2));
  }
  if (object.contains("pipeline")) {
    source.pipeline = text(object, path, "pipeline", true, "a gst-launch description, or empty for the default");
    const std::set<std::string> sinks = appsink_names(source.pipeline);
    if (!source.pipeline.empty() && sinks.count("sink") == 0 &&
        !(sinks.count("left") != 0 && sinks.count("right") != 0)) {
      refuse(join(path, "pipeline"),
             "must end in \"appsink name=sink\" (one side-by-side stream) or contain appsinks named "
             "\"left\" and \"right\" (two streams), or be empty for the source's default");
    }
  }
  if (object.contains("stall_timeout_ms")) {
    source.stall_timeout = 1e-3 * number_in(object, path, "stall_timeout_ms", 10.0, 10000.0, false, "ms");
  }
  if (source.stall_timeout <= 1.0 / source.fps) {
    refuse(join(path, "stall_timeout_ms"), "must be longer than one frame at " + join(path, "fps") + " (" +
                                               describe(1e3 / source.fps) + " ms; got " +
                                               describe(1e3 * source.stall_timeout) + ")");
  }
  if (object.contains("restart_interval_ms")) {
    source.restart_interval = 1e-3 * number_in(object, path, "restart_interval_ms", 100.0, 60000.0, false, "ms");
  }
  return out;
}

}  // namespace lapsurgie::video
