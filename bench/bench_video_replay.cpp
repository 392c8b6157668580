// The replay half of the video benchmark (issue 6): a pre-encoded,
// timestamp-striped H.264 stream sent over RTP at real time, so the console's
// own cost (first RTP packet → on screen) is measured without this machine's
// encoder in the way.
//
//   bench_video_replay encode FILE [--seconds S] [--eye 1280x720] [--fps 60]
//   bench_video_replay send FILE --port P [--seconds 60] [--fps 60] [--host 127.0.0.1]
//
// encode: side-by-side frames (a moving gradient per eye, the right eye
// shifted as a stereo pair would be) with the stamp strip: frame_index = n
// and capture_ns = 0, "no capture time" (a replay has none to measure
// glass-to-glass from; the console-added latency is what this run measures).
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "lapsurgie/devices/video/h264_sender.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace {

namespace dv = lapsurgie::devices::video;
namespace video = lapsurgie::video;

struct Arguments {
  std::string command;
  std::string file;
  double seconds = 0.0;
  int eye_width = 1280;
  int eye_height = 720;
  double fps = 60.0;
  int port = 0;
  std::string host = "127.0.0.1";
};

bool parse_number(const std::string& text, double& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc{} && end == text.data() + text.size() && out > 0.0;
}

bool parse(int argc, char** argv, Arguments& out) {
  if (argc < 3) return false;
  out.command = argv[1];
  out.file = argv[2];
  out.seconds = out.command == "encode" ? 2.0 : 60.0;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    double number = 0.0;
    if (key == "--seconds" && parse_number(value, number)) out.seconds = number;
    else if (key == "--fps" && parse_number(value, number)) out.fps = number;
    else if (key == "--port" && parse_number(value, number)) out.port = static_cast<int>(number);
    else if (key == "--host") out.host = value;
    else if (key == "--eye" && std::sscanf(value.c_str(), "%dx%d", &out.eye_width, &out.eye_height) == 2) continue;
    else return false;
  }
  if (argc % 2 == 0) return false;
  return (out.command == "encode" || (out.command == "send" && out.port > 0));
}

// One side-by-side frame: a diagonal gradient moving one pixel per frame,
// the right eye's copy 24 px to the left (a near object), neutral chroma tint.
void draw_frame(std::vector<std::uint8_t>& pixels, int width, int height, int n) {
  const int eye = width / 2;
  std::uint8_t* y = pixels.data();
  std::uint8_t* u = y + static_cast<std::size_t>(width) * height;
  std::uint8_t* v = u + static_cast<std::size_t>(width / 2) * (height / 2);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const int x = col < eye ? col : col - eye + 24;
      y[static_cast<std::size_t>(row) * width + col] = static_cast<std::uint8_t>(16 + ((x + row + n) % 220));
    }
  }
  std::memset(u, 110, static_cast<std::size_t>(width / 2) * (height / 2));
  std::memset(v, 150, static_cast<std::size_t>(width / 2) * (height / 2));
}

int encode(const Arguments& arguments) {
  dv::H264SenderOptions options;
  options.file = arguments.file;
  options.width = 2 * arguments.eye_width;
  options.height = arguments.eye_height;
  options.fps = arguments.fps;
  auto sender = dv::H264Sender::create(options);
  if (!sender) {
    std::fprintf(stderr, "bench_video_replay: %s\n", sender.error().message.c_str());
    return 1;
  }
  const int width = options.width;
  const int height = options.height;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 3 / 2);
  video::I420View image{width, height, pixels.data(), width, pixels.data() + static_cast<std::size_t>(width) * height,
                        width / 2, pixels.data() + static_cast<std::size_t>(width) * height * 5 / 4, width / 2};
  const int frames = static_cast<int>(arguments.seconds * arguments.fps);
  for (int n = 0; n < frames; ++n) {
    draw_frame(pixels, width, height, n);
    const video::FrameStamp stamp{0, static_cast<std::uint32_t>(n)};
    if (!video::write_timestamp_strip(image, stamp)) {
      std::fprintf(stderr, "bench_video_replay: %dx%d is too small for the stamp strip\n", width, height);
      return 1;
    }
    // A file sender waits for its encoder (never drops): false is an error.
    if (!sender.value()->push(image, stamp.capture_ns)) {
      std::fprintf(stderr, "bench_video_replay: encoding frame %d: %s\n", n, sender.value()->error().c_str());
      return 1;
    }
  }
  sender.value()->finish();
  const auto counters = sender.value()->counters();
  std::printf("bench_video_replay: encoded %llu frames of %dx%d at %.0f fps into %s\n",
              static_cast<unsigned long long>(counters.frames_pushed), width, height, arguments.fps,
              arguments.file.c_str());
  return 0;
}

int send(const Arguments& arguments) {
  dv::ReplayOptions options;
  options.file = arguments.file;
  options.host = arguments.host;
  options.port = arguments.port;
  options.fps = arguments.fps;
  options.seconds = arguments.seconds;
  auto sent = dv::replay_h264_over_rtp(options);
  if (!sent) {
    std::fprintf(stderr, "bench_video_replay: %s\n", sent.error().message.c_str());
    return 1;
  }
  std::printf("bench_video_replay: sent %llu frames to %s:%d in %.0f s\n", static_cast<unsigned long long>(*sent),
              arguments.host.c_str(), arguments.port, arguments.seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments arguments;
  if (!parse(argc, argv, arguments)) {
    std::fprintf(stderr,
                 "usage: bench_video_replay encode FILE [--seconds S] [--eye WxH] [--fps F]\n"
                 "       bench_video_replay send FILE --port P [--seconds S] [--fps F] [--host H]\n");
    return 2;
  }
  return arguments.command == "encode" ? encode(arguments) : send(arguments);
}
