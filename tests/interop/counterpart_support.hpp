#pragma once
// Helpers of lapsurgie-fastdds-counterpart: a payload-recording type
// support, what is recorded per topic, and a little JSON.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace lapsurgie_interop {

// A generated TopicDataType that also records the CDR encapsulation id of
// every payload it deserialises (0x0001 CDR_LE = XCDR1; 0x0007 would be XCDR2).
template <class Base>
class Recorded : public Base {
 public:
  std::atomic<uint32_t> encapsulations{0};
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length >= 2) {
      const unsigned id = (unsigned{payload->data[0]} << 8) | payload->data[1];
      if (id < 32) encapsulations |= 1u << id;
    }
    return Base::deserialize(payload, data);
  }
};

inline std::vector<int> bit_ids(uint32_t bits) {
  std::vector<int> ids;
  for (int i = 0; i < 32; i++)
    if (bits & (1u << i)) ids.push_back(i);
  return ids;
}

inline std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}
inline std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
template <class C>
std::string json_list(const C& c, std::string (*f)(const typename C::value_type&)) {
  std::string o = "[";
  for (const auto& v : c) o += (o.size() > 1 ? ", " : "") + f(v);
  return o + "]";
}
inline std::string str_item(const std::string& s) { return json_str(s); }
inline std::string num_item(const double& v) { return json_num(v); }
inline std::string int_item(const int& v) { return std::to_string(v); }
inline std::string quat_item(const std::array<double, 4>& q) {
  return "[" + json_num(q[0]) + ", " + json_num(q[1]) + ", " + json_num(q[2]) + ", " + json_num(q[3]) + "]";
}

struct TopicRecord {
  std::string type;
  uint64_t received = 0;
  double max_gap_s = 0.0;  // longest time between two receptions
  std::chrono::steady_clock::time_point last{};
  std::set<std::string> frame_ids;
  // PoseStamped
  uint64_t non_unit = 0, non_finite = 0;
  std::vector<std::array<double, 4>> non_unit_q;  // raw values, first 10
  std::array<double, 3> min{{INFINITY, INFINITY, INFINITY}}, max{{-INFINITY, -INFINITY, -INFINITY}};
  // JointState
  std::set<std::string> joint_names;
  std::vector<double> positions_seen;  // distinct position[0] values, first 10
  // Joy
  std::vector<int> buttons_changes;  // buttons[0] each time it changes

  void count() {
    const auto now = std::chrono::steady_clock::now();
    if (received > 0) max_gap_s = std::max(max_gap_s, std::chrono::duration<double>(now - last).count());
    last = now;
    received++;
  }
};

}  // namespace lapsurgie_interop
