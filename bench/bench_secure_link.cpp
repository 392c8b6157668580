// bench_secure_link: the DDS part of master → servo_cp latency, plain and
// DDS-Security side by side in one run (docs/security.md).
//
// Three participants in this process, each its own (shared memory + UDP on
// 127.0.0.1, as the demo): a dVRK stand-in writing MTMR/measured_cp at
// --rate with the wall clock as stamp; the console's DvrkMaster, which
// relays each sample at once through RobotLink::publish_commands (the
// loop's compute, identical in both modes, is left out: it is measured in
// bench_teleop); the patient side's PatientSideLink, which records servo_cp
// receive time − master stamp. Blocks of --block seconds alternate plain and
// secured so both see the same machine. Prints medians, p99 and max per mode.
//
// Usage: bench_secure_link [--seconds S (per mode, default 10)] [--rate HZ (1000)]
//                          [--block S (2)] [--domain D (201)]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds/security_qos.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/devices/security/keystore.hpp"

namespace {

namespace link = lapsurgie::devices::dds;
namespace fdds = eprosima::fastdds::dds;
using lapsurgie::teleop::Arm;

/// The dVRK stand-in: one plain Fast DDS participant writing MTMR/measured_cp.
class MasterWriter {
 public:
  MasterWriter(int domain, const eprosima::fastrtps::rtps::PropertyPolicy& security, const std::string& topic) {
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    qos.properties() = security;
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    qos.transport().user_transports.push_back(udp);
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain), qos);
    if (participant_ == nullptr) throw std::runtime_error("cannot create the master's participant");
    fdds::TypeSupport type(new geometry_msgs::msg::PoseStampedPubSubType());
    type.register_type(participant_);
    fdds::Topic* t = participant_->create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos writer_qos = fdds::DATAWRITER_QOS_DEFAULT;
    writer_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;  // ROS 2's default, as dVRK publishes
    writer_qos.history().depth = 1;
    writer_ = publisher->create_datawriter(t, writer_qos);
    if (writer_ == nullptr) throw std::runtime_error("cannot create the master's writer");
  }
  ~MasterWriter() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  MasterWriter(const MasterWriter&) = delete;
  MasterWriter& operator=(const MasterWriter&) = delete;
  void write_now() {
    const std::int64_t ns = link::wall_clock_now_ns();
    geometry_msgs::msg::PoseStamped msg;
    msg.header().stamp().sec(static_cast<std::int32_t>(ns / 1'000'000'000));
    msg.header().stamp().nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
    msg.header().frame_id("MTMR_base");
    msg.pose().position().x(0.01);
    msg.pose().orientation().w(1.0);
    writer_->write(&msg);
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

/// The console's DvrkMaster and RobotLink and the patient side, one mode.
struct Chain {
  Chain(link::DdsSettings console, link::DdsSettings robot, const eprosima::fastrtps::rtps::PropertyPolicy& dvrk)
      : master_writer(console.domain_id, dvrk, "rt/" + console.master_names[1] + "/measured_cp") {
    link::PatientSideCallbacks callbacks;
    callbacks.on_servo_cp = [this](Arm, const link::ServoCommand& c) {
      if (!recording.load()) return;
      const double latency = c.received - c.pose.stamp();
      std::lock_guard lock(mutex);
      latencies.push_back(latency);
    };
    patient = take(link::PatientSideLink::create(robot, callbacks));
    link = take(link::RobotLink::create(console, {}));
    master = take(link::make_dvrk_master(console));
    lapsurgie::devices::MasterSink sink;
    sink.sample = [this](Arm arm, const lapsurgie::teleop::MasterSample& sample) {
      if (arm != Arm::right) return;
      link::CommandFrame frame;
      link::ArmCommand& right = frame.arms[1];
      right.published = true;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(0.3, -0.1, 0.9);
      right.base_T_ee = link::FramePose::from(pose);
      right.base_T_tt = link::FramePose::from(pose);
      right.master_stamp_ns = sample.stamp_ns;
      link->publish_commands(frame);
    };
    if (auto started = master->start(sink); !started) throw std::runtime_error(started.error().message);
  }
  ~Chain() { master->stop(); }
  template <typename T>
  static T take(lapsurgie::Expected<T> made) {
    if (!made) throw std::runtime_error(made.error().message);
    return std::move(made).value();
  }
  MasterWriter master_writer;
  std::unique_ptr<link::PatientSideLink> patient;
  std::unique_ptr<link::RobotLink> link;
  std::unique_ptr<lapsurgie::devices::MasterInput> master;
  std::atomic<bool> recording{false};
  std::mutex mutex;
  std::vector<double> latencies;
};

/// Writes at `rate` for `seconds` on absolute deadlines.
void drive(Chain& chain, double rate, double seconds) {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  auto next = std::chrono::steady_clock::now();
  const auto end = next + std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds));
  while (next < end) {
    chain.master_writer.write_now();
    next += period;
    std::this_thread::sleep_until(next);
  }
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double option(int argc, char** argv, const char* name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == name) return std::atof(argv[i + 1]);
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = option(argc, argv, "--seconds", 10.0);
  const double rate = option(argc, argv, "--rate", 1000.0);
  const double block = option(argc, argv, "--block", 2.0);
  const int domain = static_cast<int>(option(argc, argv, "--domain", 201.0));
  std::string pattern = (std::filesystem::temp_directory_path() / "lapsurgie-bench-keystore-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) return 1;
  const std::string keystore = pattern + "/keystore";
  if (auto made = lapsurgie::devices::security::init_keystore(keystore); !made) {
    std::fprintf(stderr, "bench_secure_link: %s\n", made.error().message.c_str());
    return 1;
  }
  try {
    link::DdsSettings plain;
    plain.domain_id = domain;
    plain.loopback_only = true;
    link::DdsSettings secured_console = plain;
    secured_console.domain_id = domain + 1;
    secured_console.security_keystore = keystore;
    secured_console.security_enclave = "console";
    link::DdsSettings secured_robot = secured_console;
    secured_robot.security_enclave = "robot";
    auto dvrk = link::security_properties(keystore, "dvrk");
    if (!dvrk) throw std::runtime_error(dvrk.error().message);
    Chain plain_chain(plain, plain, {});
    Chain secured_chain(secured_console, secured_robot, *dvrk);
    // Discovery and the security handshakes first: 1 s of unrecorded traffic.
    drive(plain_chain, rate, 1.0);
    drive(secured_chain, rate, 1.0);
    for (double done = 0.0; done < seconds; done += block) {
      for (Chain* chain : {&plain_chain, &secured_chain}) {
        chain->recording = true;
        drive(*chain, rate, std::min(block, seconds - done));
        chain->recording = false;
      }
    }
    std::printf("master -> servo_cp over DDS (relay in the console's listener), %.0f Hz, %.0f s per mode\n", rate,
                seconds);
    std::printf("%-9s %9s %10s %10s %10s\n", "mode", "samples", "p50 us", "p99 us", "max us");
    for (auto [name, chain] : {std::pair{"plain", &plain_chain}, std::pair{"secured", &secured_chain}}) {
      std::lock_guard lock(chain->mutex);
      const auto& v = chain->latencies;
      std::printf("%-9s %9zu %10.1f %10.1f %10.1f\n", name, v.size(), 1e6 * quantile(v, 0.5), 1e6 * quantile(v, 0.99),
                  1e6 * quantile(v, 1.0));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_secure_link: %s\n", e.what());
    std::filesystem::remove_all(pattern);
    return 1;
  }
  std::filesystem::remove_all(pattern);
  return 0;
}
