#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/video/video_config.hpp"

namespace lapsurgie::video {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

fs::path resources_dir() { return fs::path(LAPSURGIE_SHIPPED_PROFILE_FILE).parent_path().parent_path(); }

json shipped_document() {
  std::ifstream stream(resources_dir() / "config" / "console-default.json");
  EXPECT_TRUE(stream);
  return json::parse(stream);
}

// The refusal of read_video_config for `object`, or "" when it was accepted.
std::string refusal(const json& object) {
  try {
    (void)read_video_config(object, "video");
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return {};
}

void expect_defaults(const VideoConfig& config) {
  EXPECT_TRUE(config.enabled);
  EXPECT_EQ(config.source.kind, SourceKind::simulator);
  EXPECT_EQ(config.source.eye_width, 1280);
  EXPECT_EQ(config.source.eye_height, 720);
  EXPECT_EQ(config.source.fps, 60.0);
  EXPECT_EQ(config.source.left_device, "/dev/video0");
  EXPECT_EQ(config.source.right_device, "/dev/video2");
  EXPECT_EQ(config.source.device, "/dev/video0");
  EXPECT_EQ(config.source.address, "127.0.0.1");
  EXPECT_FALSE(config.source.srtp);
  EXPECT_EQ(config.source.srtp_key_file, "");
  EXPECT_EQ(config.source.port, 5600);
  EXPECT_EQ(config.source.pipeline, "");
  EXPECT_DOUBLE_EQ(config.source.stall_timeout, 0.25);
  EXPECT_DOUBLE_EQ(config.source.restart_interval, 1.0);
}

TEST(VideoConfig, EmptyObjectGivesTheDocumentedDefaults) {
  expect_defaults(read_video_config(json::object(), "video"));
  expect_defaults(VideoConfig{});
}

TEST(VideoConfig, ShippedConsoleConfigurationHasTheDefaults) {
  expect_defaults(teleop::default_config().video);
  const json document = shipped_document();
  if (document.contains("video")) expect_defaults(read_video_config(document.at("video"), "video"));
}

TEST(VideoConfig, EveryKeyIsRead) {
  const VideoConfig config = read_video_config(
      json{{"source", "v4l2_pair"}, {"enabled", false}, {"eye_width", 1920}, {"eye_height", 1080},
           {"fps", 30}, {"left_device", "/dev/video4"}, {"right_device", "/dev/video6"},
           {"device", "/dev/video8"}, {"address", "239.0.0.1"}, {"port", 5004},
           {"pipeline", "v4l2src device=/dev/video4 ! videoconvert ! appsink name=left "
                        "v4l2src device=/dev/video6 ! videoconvert ! appsink name=right"},
           {"stall_timeout_ms", 500}, {"restart_interval_ms", 2000}},
      "video");
  EXPECT_FALSE(config.enabled);
  EXPECT_EQ(config.source.kind, SourceKind::v4l2_pair);
  EXPECT_EQ(config.source.eye_width, 1920);
  EXPECT_EQ(config.source.eye_height, 1080);
  EXPECT_EQ(config.source.fps, 30.0);
  EXPECT_EQ(config.source.left_device, "/dev/video4");
  EXPECT_EQ(config.source.right_device, "/dev/video6");
  EXPECT_EQ(config.source.device, "/dev/video8");
  EXPECT_EQ(config.source.address, "239.0.0.1");
  EXPECT_EQ(config.source.port, 5004);
  EXPECT_DOUBLE_EQ(config.source.stall_timeout, 0.5);
  EXPECT_DOUBLE_EQ(config.source.restart_interval, 2.0);
  const VideoConfig one_sink = read_video_config(
      json{{"pipeline", "udpsrc port=5000 ! application/x-rtp ! rtph264depay ! avdec_h264 ! appsink name=sink"}},
      "video");
  EXPECT_NE(one_sink.source.pipeline.find("appsink name=sink"), std::string::npos);
}

TEST(VideoConfig, SrtpAndItsKeyFileAreRead) {
  const VideoConfig config =
      read_video_config(json{{"srtp", true}, {"srtp_key_file", "/etc/lapsurgie/video/srtp.key"}}, "video");
  EXPECT_TRUE(config.source.srtp);
  EXPECT_EQ(config.source.srtp_key_file, "/etc/lapsurgie/video/srtp.key");
  EXPECT_EQ(find_srtp_violation(config.source), "");
  VideoSourceConfig secured;  // what the console's --security sets after reading
  secured.srtp = true;
  EXPECT_NE(find_srtp_violation(secured).find("srtp_key_file: required"), std::string::npos);
  secured.srtp_key_file = "/keystore/video/srtp.key";
  EXPECT_EQ(find_srtp_violation(secured), "");
  EXPECT_FALSE(read_video_config(json{{"srtp", false}}, "video").source.srtp);
}

TEST(VideoConfig, SourceKindNamesRoundTrip) {
  for (SourceKind kind : {SourceKind::test_pattern, SourceKind::v4l2_pair, SourceKind::v4l2_side_by_side,
                          SourceKind::rtp_h264, SourceKind::simulator}) {
    EXPECT_EQ(source_kind_from_string(to_string(kind)), kind);
    EXPECT_EQ(read_video_config(json{{"source", std::string(to_string(kind))}}, "video").source.kind, kind);
  }
  EXPECT_FALSE(source_kind_from_string("rtp").has_value());
}

TEST(VideoConfig, BadValuesAreRefusedNamingKeyAndRule) {
  struct Case {
    json object;
    const char* message;
  };
  const std::vector<Case> cases{
      {json{{"port", 0}}, "key 'video.port': must be an integer in [1, 65535] (got 0)"},
      {json{{"port", 70000}}, "key 'video.port': must be an integer in [1, 65535] (got 70000)"},
      {json{{"port", 5600.5}}, "key 'video.port': must be an integer in [1, 65535] (got 5600.5)"},
      {json{{"port", "5600"}}, "key 'video.port': must be an integer in [1, 65535] (got string)"},
      {json{{"eye_width", 1281}}, "key 'video.eye_width': must be an even integer in [64, 4096] (got 1281)"},
      {json{{"eye_height", 32}}, "key 'video.eye_height': must be an even integer in [64, 4096] (got 32)"},
      {json{{"eye_width", 8192}}, "key 'video.eye_width': must be an even integer in [64, 4096] (got 8192)"},
      {json{{"fps", 0}}, "key 'video.fps': must be a number in (0, 240] frames/s (got 0)"},
      {json{{"fps", 300}}, "key 'video.fps': must be a number in (0, 240] frames/s (got 300)"},
      {json{{"source", "hdmi"}}, "key 'video.source': must be one of \"test_pattern\", \"v4l2_pair\", "
                                 "\"v4l2_side_by_side\", \"rtp_h264\", \"simulator\" (got \"hdmi\")"},
      {json{{"source", 3}}, "key 'video.source': must be one of"},
      {json{{"enabled", "yes"}}, "key 'video.enabled': must be true or false (got string)"},
      {json{{"device", ""}}, "key 'video.device': must be a non-empty string"},
      {json{{"left_device", " "}}, "key 'video.left_device': must be a non-empty string"},
      {json{{"source", "v4l2_pair"}, {"left_device", "/dev/video0"}, {"right_device", "/dev/video0"}},
       "key 'video.right_device': must differ from left_device"},
      {json{{"address", ""}}, "key 'video.address': must be a non-empty string"},
      {json{{"srtp", "yes"}}, "key 'video.srtp': must be true or false (got string)"},
      {json{{"srtp", true}}, "key 'video.srtp_key_file': required when srtp is true (a file of 60 hex digits, "
                             "mode 0600; the console's --security KEYSTORE supplies KEYSTORE/video/srtp.key"},
      {json{{"srtp", true}, {"srtp_key_file", ""}}, "key 'video.srtp_key_file': must be a non-empty string"},
      {json{{"srtp_key_file", "/etc/lapsurgie/srtp.key"}}, "key 'video.srtp_key_file': only with srtp true"},
      {json{{"pipeline", "videotestsrc ! autovideosink"}}, "key 'video.pipeline': must end in \"appsink name=sink\""},
      {json{{"pipeline", "videotestsrc ! appsink name=left"}}, "key 'video.pipeline': must end in"},
      {json{{"pipeline", 3}}, "key 'video.pipeline': must be a string"},
      {json{{"stall_timeout_ms", 5}}, "key 'video.stall_timeout_ms': must be a number in [10, 10000] ms (got 5)"},
      {json{{"fps", 50}, {"stall_timeout_ms", 20}},
       "key 'video.stall_timeout_ms': must be longer than one frame at video.fps (20 ms; got 20)"},
      {json{{"restart_interval_ms", 50}}, "key 'video.restart_interval_ms': must be a number in [100, 60000] ms"},
      {json{{"stall_timeout", 250}}, "key 'video.stall_timeout': unknown key (allowed: source, enabled"},
      {json::array(), "key 'video': must be an object with keys source, enabled"},
  };
  for (const Case& c : cases) {
    const std::string message = refusal(c.object);
    EXPECT_EQ(message.rfind(c.message, 0), 0u) << c.object.dump() << "\n  got:  " << message
                                                << "\n  want: " << c.message;
  }
}

TEST(VideoConfig, TheConsoleConfigurationReadsItsVideoSection) {
  json document = shipped_document();
  document["video"] = json{{"source", "test_pattern"}, {"fps", 30}};
  const auto parsed = teleop::parse_config(document.dump(), "console.json", resources_dir());
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_EQ(parsed->video.source.kind, SourceKind::test_pattern);
  EXPECT_EQ(parsed->video.source.fps, 30.0);

  document["video"] = json{{"port", 0}};
  const auto refused = teleop::parse_config(document.dump(), "console.json", resources_dir());
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message,
            "console.json: key 'video.port': must be an integer in [1, 65535] (got 0)");

  document.erase("video");
  const auto without = teleop::parse_config(document.dump(), "console.json", resources_dir());
  ASSERT_TRUE(without) << without.error().message;
  expect_defaults(without->video);
}

}  // namespace
}  // namespace lapsurgie::video
