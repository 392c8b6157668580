#include "video_setup.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "lapsurgie/devices/video/srtp_key.hpp"

namespace lapsurgie::app {
namespace {

constexpr const char* kSpecRule =
    "--video: must be none, config, test, simulator, rtp:PORT, v4l2:LEFT,RIGHT or v4l2-sbs:DEVICE";

std::optional<int> port_number(const std::string& text) {
  int port = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), port);
  if (error != std::errc{} || end != text.data() + text.size() || port < 1 || port > 65535) return std::nullopt;
  return port;
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

Error refused(const std::string& spec) { return Error{std::string(kSpecRule) + " (got '" + spec + "')"}; }

}  // namespace

std::vector<std::string> VideoPlan::simulator_arguments() const {
  if (!enabled || !simulator_port) return {};
  std::vector<std::string> arguments{"--video-port", std::to_string(*simulator_port)};
  if (source.srtp) {
    arguments.emplace_back("--srtp-key");
    arguments.push_back(source.srtp_key_file);
  }
  return arguments;
}

std::string VideoPlan::describe() const {
  if (!enabled) return "no video";
  const auto& s = source;
  std::string out = std::string(video::to_string(s.kind)) + " " + std::to_string(s.eye_width) + "x" +
                    std::to_string(s.eye_height) + " per eye";
  if (s.kind == video::SourceKind::rtp_h264 || s.kind == video::SourceKind::simulator) {
    out += " on UDP " + s.address + ":" + std::to_string(s.port);
    if (s.srtp) out += " (SRTP)";
  }
  return out;
}

Expected<VideoPlan> plan_video(const video::VideoConfig& configured, const std::optional<std::string>& spec,
                               bool demo) {
  VideoPlan plan;
  plan.enabled = configured.enabled;
  plan.source = configured.source;
  const std::string word = spec.value_or(demo ? "simulator" : "config");
  if (word == "none") {
    plan.enabled = false;
    return plan;
  }
  if (word == "config") return plan;
  plan.enabled = true;
  plan.source.pipeline.clear();  // a custom pipeline belongs to the configured kind only
  if (word == "test") {
    plan.source.kind = video::SourceKind::test_pattern;
  } else if (word == "simulator") {
    plan.source.kind = video::SourceKind::simulator;
  } else if (starts_with(word, "rtp:")) {
    const auto port = port_number(word.substr(4));
    if (!port) return refused(word);
    plan.source.kind = video::SourceKind::rtp_h264;
    plan.source.port = *port;
  } else if (starts_with(word, "v4l2:")) {
    const std::string devices = word.substr(5);
    const std::size_t comma = devices.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == devices.size()) return refused(word);
    plan.source.kind = video::SourceKind::v4l2_pair;
    plan.source.left_device = devices.substr(0, comma);
    plan.source.right_device = devices.substr(comma + 1);
  } else if (starts_with(word, "v4l2-sbs:") && word.size() > 9) {
    plan.source.kind = video::SourceKind::v4l2_side_by_side;
    plan.source.device = word.substr(9);
  } else {
    return refused(word);
  }
  if (demo && plan.source.kind == video::SourceKind::simulator) {
    // The demo's simulator is a child of this console: a private port, on
    // this machine only, like its DDS domain.
    auto port = free_udp_port();
    if (!port) return port.error();
    plan.source.port = *port;
    plan.source.address = "127.0.0.1";
    plan.simulator_port = *port;
  }
  return plan;
}

Expected<bool> secure_video_plan(VideoPlan& plan, const std::string& keystore_dir) {
  if (!plan.enabled) return false;
  auto key_file = devices::video::ensure_keystore_srtp_key(keystore_dir);
  if (!key_file) return Error{"--security: " + key_file.error().message};
  plan.source.srtp = true;
  plan.source.srtp_key_file = std::move(key_file).value();
  return true;
}

Expected<int> free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return Error{std::string("cannot open a UDP socket: ") + std::strerror(errno)};
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof(address);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  const int saved = errno;
  ::close(fd);
  if (!ok) return Error{std::string("cannot find a free UDP port: ") + std::strerror(saved)};
  return static_cast<int>(ntohs(address.sin_port));
}

}  // namespace lapsurgie::app
