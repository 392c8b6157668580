// lapsurgie-fastdds-counterpart: a small stand-in for the console's Fast DDS
// side, built from the console's own fastddsgen types (lapsurgie_dds_types),
// to prove wire compatibility with lapsurgie-cyclone-peer. It subscribes the
// master topics (BEST_EFFORT, KEEP_LAST 1, no deadline unless asked), and for
// every MTMR sample publishes rt<prefix>/right/servo_cp and tool/setpoint_cp
// carrying the sample's stamp, and a ConsoleState (RELIABLE writers). It
// writes a JSON report of what it received at exit (SIGINT/SIGTERM or
// --run-for).
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie_msgs/msg/ConsoleState.h"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/Joy.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

#include "counterpart_support.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

using namespace lapsurgie_interop;

constexpr auto kOk = eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Options {
  uint32_t domain = 0;
  std::string prefix = "/lapsurgie";
  std::string report;
  double run_for = 120.0;
  double deadline_ms = 0.0;
  bool loopback = false;
};

// DomainParticipantListener is also a DataReaderListener: one object serves both.
class Counterpart : public fdds::DomainParticipantListener {
 public:
  explicit Counterpart(Options o) : opt_(std::move(o)) {}

  bool open() {
    fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
    pq.name("lapsurgie-fastdds-counterpart");
    if (opt_.loopback) {
      pq.transport().use_builtin_transports = false;
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList.emplace_back("127.0.0.1");
      pq.transport().user_transports.push_back(udp);
      rtps::Locator_t peer;
      rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);  // port 0: the well-known ports
      pq.wire_protocol().builtin.initialPeersList.push_back(peer);
    }
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(opt_.domain, pq, this, fdds::StatusMask::none());
    if (participant_ == nullptr) return false;
    pose_type_ = new Recorded<geometry_msgs::msg::PoseStampedPubSubType>();
    joint_type_ = new Recorded<sensor_msgs::msg::JointStatePubSubType>();
    joy_type_ = new Recorded<sensor_msgs::msg::JoyPubSubType>();
    // Held here as well, so the recorded encapsulations outlive the participant.
    types_ = {fdds::TypeSupport(pose_type_), fdds::TypeSupport(joint_type_), fdds::TypeSupport(joy_type_),
              fdds::TypeSupport(new lapsurgie_msgs::msg::ConsoleStatePubSubType())};
    for (auto& t : types_) t.register_type(participant_);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (subscriber_ == nullptr || publisher_ == nullptr) return false;

    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 1;
    wq.representation().m_value.assign(1, fdds::XCDR_DATA_REPRESENTATION);  // announced, as the console does
    servo_ = add_writer("rt" + opt_.prefix + "/right/servo_cp", pose_type_->getName(), wq);
    setpoint_ = add_writer("rt" + opt_.prefix + "/right/tool/setpoint_cp", pose_type_->getName(), wq);
    state_ = add_writer("rt" + opt_.prefix + "/console/state", "lapsurgie_msgs::msg::dds_::ConsoleState_", wq);
    // Writers first: the readers' listeners answer on them.
    if (servo_ == nullptr || setpoint_ == nullptr || state_ == nullptr) return false;

    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 1;
    if (opt_.deadline_ms > 0) rq.deadline().period = eprosima::fastrtps::Duration_t(opt_.deadline_ms * 1e-3);
    for (const char* t : {"rt/MTML/measured_cp", "rt/MTMR/measured_cp"})
      if (!add_reader(t, pose_type_->getName(), rq)) return false;
    for (const char* t : {"rt/MTML/gripper/measured_js", "rt/MTMR/gripper/measured_js"})
      if (!add_reader(t, joint_type_->getName(), rq)) return false;
    for (const char* t : {"rt/console/clutch", "rt/console/operator_present", "rt/console/camera"})
      if (!add_reader(t, joy_type_->getName(), rq)) return false;
    return true;
  }

  void close() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  // ---- discovery: the type names the remote endpoints announce ----
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER || is_local(info.info.guid())) return;
    std::lock_guard<std::mutex> lock(discovery_mutex_);
    remote_writers_[info.info.topicName().c_str()].insert(info.info.typeName().c_str());
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER || is_local(info.info.guid())) return;
    std::lock_guard<std::mutex> lock(discovery_mutex_);
    remote_readers_[info.info.topicName().c_str()].insert(info.info.typeName().c_str());
  }

  // ---- data ----
  void on_data_available(fdds::DataReader* reader) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    fdds::SampleInfo si;
    if (reader->type()->getName() == pose_type_->getName()) {
      geometry_msgs::msg::PoseStamped m;
      while (reader->take_next_sample(&m, &si) == kOk)
        if (si.valid_data) on_pose(topic, m);
    } else if (reader->type()->getName() == joint_type_->getName()) {
      sensor_msgs::msg::JointState m;
      while (reader->take_next_sample(&m, &si) == kOk) {
        if (!si.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        TopicRecord& r = record(topic);
        r.frame_ids.insert(m.header().frame_id());
        for (const auto& n : m.name()) r.joint_names.insert(n);
        if (!m.position().empty() && r.positions_seen.size() < 10 &&
            (r.positions_seen.empty() || r.positions_seen.back() != m.position()[0]))
          r.positions_seen.push_back(m.position()[0]);
      }
    } else {
      sensor_msgs::msg::Joy m;
      while (reader->take_next_sample(&m, &si) == kOk) {
        if (!si.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        TopicRecord& r = record(topic);
        const int b = m.buttons().empty() ? -1 : m.buttons()[0];
        if (r.buttons_changes.empty() || r.buttons_changes.back() != b) r.buttons_changes.push_back(b);
        if (topic == "rt/console/clutch") clutch_ = b == 1;
        if (topic == "rt/console/operator_present") operator_present_ = b == 1;
      }
    }
  }

  bool write_report() {  // after close(): no listener runs any more
    std::lock_guard<std::mutex> lock(mutex_);
    std::lock_guard<std::mutex> dlock(discovery_mutex_);
    std::ostringstream o;
    o << "{\n  \"counterpart\": \"lapsurgie-fastdds-counterpart (Fast DDS 2.9, fastddsgen types)\",\n";
    o << "  \"received\": {";
    bool first = true;
    for (const auto& [topic, r] : topics_) {
      o << (first ? "\n    " : ",\n    ") << json_str(topic) << ": {\"type_name\": " << json_str(r.type)
        << ", \"received\": " << r.received << ", \"max_gap_s\": " << json_num(r.max_gap_s)
        << ", \"writer_type_names\": " << json_list(remote_writers_[topic], str_item)
        << ", \"encapsulations\": " << json_list(encapsulations(r.type), int_item)
        << ", \"frame_ids\": " << json_list(r.frame_ids, str_item);
      if (r.type == pose_type_->getName()) {
        o << ", \"non_unit_quaternions\": " << r.non_unit << ", \"non_unit_quaternion_values\": "
          << json_list(r.non_unit_q, quat_item) << ", \"non_finite\": " << r.non_finite
          << ", \"position_min\": " << json_list(r.min, num_item)
          << ", \"position_max\": " << json_list(r.max, num_item);
      } else if (r.type == joint_type_->getName()) {
        o << ", \"names\": " << json_list(r.joint_names, str_item)
          << ", \"positions_seen\": " << json_list(r.positions_seen, num_item);
      } else {
        o << ", \"buttons_changes\": " << json_list(r.buttons_changes, int_item);
      }
      o << "}";
      first = false;
    }
    o << "\n  },\n  \"published\": {\"servo_cp\": " << servo_count_.load() << ", \"tool_setpoint_cp\": "
      << setpoint_count_.load() << ", \"console_state\": " << state_count_.load() << "},\n  \"remote_readers\": {";
    first = true;
    for (const auto& [topic, types] : remote_readers_) {
      o << (first ? "\n    " : ",\n    ") << json_str(topic) << ": " << json_list(types, str_item);
      first = false;
    }
    o << "\n  }\n}\n";
    std::ofstream f(opt_.report, std::ios::trunc);
    f << o.str();
    return static_cast<bool>(f);
  }

 private:
  bool add_reader(const std::string& topic, const std::string& type, const fdds::DataReaderQos& q) {
    fdds::Topic* t = participant_->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) return false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      topics_[topic].type = type;
    }
    // Never call into Fast DDS holding a lock its callbacks take.
    return subscriber_->create_datareader(t, q, this) != nullptr;
  }
  fdds::DataWriter* add_writer(const std::string& topic, const std::string& type, const fdds::DataWriterQos& q) {
    fdds::Topic* t = participant_->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT);
    return t == nullptr ? nullptr : publisher_->create_datawriter(t, q);
  }
  bool is_local(const rtps::GUID_t& guid) const {
    return participant_ != nullptr && guid.guidPrefix == participant_->guid().guidPrefix;
  }
  TopicRecord& record(const std::string& topic) {
    TopicRecord& r = topics_[topic];
    r.count();
    return r;
  }
  std::vector<int> encapsulations(const std::string& type) const {
    if (type == pose_type_->getName()) return bit_ids(pose_type_->encapsulations);
    if (type == joint_type_->getName()) return bit_ids(joint_type_->encapsulations);
    return bit_ids(joy_type_->encapsulations);
  }

  void on_pose(const std::string& topic, const geometry_msgs::msg::PoseStamped& m) {
    geometry_msgs::msg::PoseStamped setpoint, servo;
    lapsurgie_msgs::msg::ConsoleState state;
    if (!record_pose(topic, m, setpoint, servo, state)) return;
    // Written outside the lock (Fast DDS may call back into this object).
    setpoint_->write(&setpoint);
    setpoint_count_++;
    servo_->write(&servo);
    servo_count_++;
    state_->write(&state);
    state_count_++;
  }

  // Records the sample; true if it is an MTMR one to answer (messages filled).
  bool record_pose(const std::string& topic, const geometry_msgs::msg::PoseStamped& m,
                   geometry_msgs::msg::PoseStamped& setpoint, geometry_msgs::msg::PoseStamped& servo,
                   lapsurgie_msgs::msg::ConsoleState& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    TopicRecord& r = topics_[topic];
    r.count();
    r.frame_ids.insert(m.header().frame_id());
    const auto& p = m.pose().position();
    const auto& q = m.pose().orientation();
    const std::array<double, 3> pv{{p.x(), p.y(), p.z()}};
    const std::array<double, 4> qv{{q.x(), q.y(), q.z(), q.w()}};
    bool finite = true;
    for (int i = 0; i < 3; i++) {
      finite = finite && std::isfinite(pv[i]);
      if (std::isfinite(pv[i])) {
        r.min[i] = std::min(r.min[i], pv[i]);
        r.max[i] = std::max(r.max[i], pv[i]);
      }
    }
    for (double v : qv) finite = finite && std::isfinite(v);
    if (!finite) r.non_finite++;
    const double norm = std::sqrt(qv[0] * qv[0] + qv[1] * qv[1] + qv[2] * qv[2] + qv[3] * qv[3]);
    if (std::isfinite(norm) && std::fabs(norm - 1.0) >= 1e-6) {
      r.non_unit++;
      if (r.non_unit_q.size() < 10) r.non_unit_q.push_back(qv);
    }
    if (topic != "rt/MTMR/measured_cp") return false;
    answer(m, pv, setpoint, servo, st);
    return true;
  }

  // A miniature console: relative mapping at scale 0.2 while engaged
  // (operator present, clutch released), frozen while clutched.
  void answer(const geometry_msgs::msg::PoseStamped& m, const std::array<double, 3>& p,
              geometry_msgs::msg::PoseStamped& setpoint, geometry_msgs::msg::PoseStamped& out,
              lapsurgie_msgs::msg::ConsoleState& st) {
    const bool engaged = operator_present_ && !clutch_;
    if (engaged && !was_engaged_ && std::isfinite(p[0] + p[1] + p[2])) {
      anchor_ = p;
      tip0_ = tip_;
      was_engaged_ = true;
    } else if (!engaged) {
      was_engaged_ = false;
    }
    std::array<double, 3> tip = tip_;
    if (was_engaged_)
      for (int i = 0; i < 3; i++) tip[i] = tip0_[i] + 0.2 * (p[i] - anchor_[i]);
    if (std::isfinite(tip[0] + tip[1] + tip[2])) tip_ = tip;  // a non-finite one is sent once, not kept

    out.header().stamp(m.header().stamp());
    out.header().frame_id("base");
    out.pose().orientation(m.pose().orientation());
    out.pose().position().x(tip[0]);
    out.pose().position().y(tip[1]);
    out.pose().position().z(tip[2]);
    setpoint = out;
    out.pose().position().z(tip[2] + 0.10);  // wrist 10 cm behind the tip

    st.header().stamp(m.header().stamp());
    for (const char* arm : {"left", "right"}) {
      lapsurgie_msgs::msg::ArmStatus a;
      a.arm(arm);
      a.state(!operator_present_ ? "ready" : clutch_ ? "clutched" : "engaged");
      a.engaged(engaged);
      a.clutched(operator_present_ && clutch_);
      st.arms().push_back(a);
    }
    st.operator_present(operator_present_);
    st.clutch(clutch_);
    st.robot_state("ENABLED");
    st.status_text("fastdds counterpart");
  }

  Options opt_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter *servo_ = nullptr, *setpoint_ = nullptr, *state_ = nullptr;
  std::vector<fdds::TypeSupport> types_;
  Recorded<geometry_msgs::msg::PoseStampedPubSubType>* pose_type_ = nullptr;
  Recorded<sensor_msgs::msg::JointStatePubSubType>* joint_type_ = nullptr;
  Recorded<sensor_msgs::msg::JoyPubSubType>* joy_type_ = nullptr;
  std::mutex mutex_;            // topics_ and the mini console's state
  std::mutex discovery_mutex_;  // remote_writers_, remote_readers_
  std::map<std::string, TopicRecord> topics_;
  std::map<std::string, std::set<std::string>> remote_writers_, remote_readers_;
  bool operator_present_ = false, clutch_ = false, was_engaged_ = false;
  std::array<double, 3> tip_{{0.0, 0.0, 0.15}}, tip0_{{0.0, 0.0, 0.15}}, anchor_{{0.0, 0.0, 0.0}};
  std::atomic<uint64_t> servo_count_{0}, setpoint_count_{0}, state_count_{0};
};

int usage(const char* why) {
  std::fprintf(stderr,
               "lapsurgie-fastdds-counterpart: %s\nusage: lapsurgie-fastdds-counterpart --report FILE "
               "[--domain N] [--prefix /P] [--run-for S] [--reader-deadline-ms MS] [--loopback]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; i++) {
    const std::string a = argv[i];
    if (a == "--loopback") {
      opt.loopback = true;
      continue;
    }
    if (i + 1 >= argc) return usage(("unknown option or missing value: " + a).c_str());
    const std::string v = argv[++i];
    try {
      if (a == "--domain") opt.domain = static_cast<uint32_t>(std::stoul(v));
      else if (a == "--prefix") opt.prefix = v;
      else if (a == "--report") opt.report = v;
      else if (a == "--run-for") opt.run_for = std::stod(v);
      else if (a == "--reader-deadline-ms") opt.deadline_ms = std::stod(v);
      else return usage(("unknown option " + a).c_str());
    } catch (const std::exception&) {
      return usage(("bad value for " + a).c_str());
    }
  }
  if (opt.report.empty()) return usage("--report is required");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  Counterpart c(opt);
  if (!c.open()) {
    std::fprintf(stderr, "lapsurgie-fastdds-counterpart: cannot create the DDS entities\n");
    c.close();
    return 1;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.run_for);
  while (!g_stop && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  c.close();  // no listener runs after this
  if (!c.write_report()) {
    std::fprintf(stderr, "lapsurgie-fastdds-counterpart: cannot write %s\n", opt.report.c_str());
    return 1;
  }
  return 0;
}
