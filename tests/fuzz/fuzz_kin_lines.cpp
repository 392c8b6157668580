// lapsurgie-kin's input lines (core tools kin_protocol, g1_kin_protocol):
// byte 0 picks the processor, 0 instrument forward, 1 instrument inverse,
// 2 G1 arm forward, 3 G1 arm inverse; the rest is split into lines. Every
// line must answer one single-line JSON object, as the protocol promises.
#include <nlohmann/json.hpp>

#include "fuzz_common.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/tools/g1_kin_protocol.hpp"
#include "lapsurgie/tools/kin_protocol.hpp"

namespace {

namespace tools = lapsurgie::tools;

void check_answer(const std::string& out) {
  lapsurgie::fuzz::check(out.find('\n') == std::string::npos, "an answer spans lines");
  const auto parsed = nlohmann::json::parse(out, nullptr, false);
  lapsurgie::fuzz::check(parsed.is_object(), "an answer is not a JSON object");
}

template <typename Processor>
void run_lines(const Processor& processor, std::string_view text) {
  while (!text.empty()) {
    const auto end = text.find('\n');
    check_answer(processor.process(text.substr(0, end)));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const tools::KinLineProcessor forward(tools::KinMode::forward, lapsurgie::kinematics::shipped_profile(), false);
  static const tools::KinLineProcessor inverse(tools::KinMode::inverse, lapsurgie::kinematics::shipped_profile(), false);
  static const tools::G1KinLineProcessor g1_forward(tools::G1KinMode::forward, lapsurgie::robot::G1Model::shipped(),
                                                    false);
  static const tools::G1KinLineProcessor g1_inverse(tools::G1KinMode::inverse, lapsurgie::robot::G1Model::shipped(),
                                                    false);
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 4, in)) return 0;
  const auto text = lapsurgie::fuzz::as_text(in.data, in.size);
  switch (in.kind) {
    case 0: run_lines(forward, text); break;
    case 1: run_lines(inverse, text); break;
    case 2: run_lines(g1_forward, text); break;
    default: run_lines(g1_inverse, text); break;
  }
  return 0;
}
