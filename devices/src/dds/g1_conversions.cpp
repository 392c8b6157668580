#include "g1_conversions.hpp"

namespace lapsurgie::devices::dds {
namespace g1 = robot::g1;
using unitree_hg::msg::dds_::IMUState_;
using unitree_hg::msg::dds_::LowCmd_;
using unitree_hg::msg::dds_::LowState_;
using unitree_hg::msg::dds_::MotorCmd_;
using unitree_hg::msg::dds_::MotorState_;

namespace {

MotorCmd_ to_dds(const g1::MotorCmd& c) {
  MotorCmd_ m;
  m.mode(c.mode);
  m.q(c.q);
  m.dq(c.dq);
  m.tau(c.tau);
  m.kp(c.kp);
  m.kd(c.kd);
  m.reserve(c.reserve);
  return m;
}

g1::MotorCmd from_dds(const MotorCmd_& m) {
  return g1::MotorCmd{m.mode(), m.q(), m.dq(), m.tau(), m.kp(), m.kd(), m.reserve()};
}

MotorState_ to_dds(const g1::MotorState& s) {
  MotorState_ m;
  m.mode(s.mode);
  m.q(s.q);
  m.dq(s.dq);
  m.ddq(s.ddq);
  m.tau_est(s.tau_est);
  m.temperature(s.temperature);
  m.vol(s.vol);
  m.sensor(s.sensor);
  m.motorstate(s.motorstate);
  m.reserve(s.reserve);
  return m;
}

g1::MotorState from_dds(const MotorState_& m) {
  g1::MotorState s;
  s.mode = m.mode();
  s.q = m.q();
  s.dq = m.dq();
  s.ddq = m.ddq();
  s.tau_est = m.tau_est();
  s.temperature = m.temperature();
  s.vol = m.vol();
  s.sensor = m.sensor();
  s.motorstate = m.motorstate();
  s.reserve = m.reserve();
  return s;
}

IMUState_ to_dds(const g1::ImuState& s) {
  IMUState_ m;
  m.quaternion(s.quaternion);
  m.gyroscope(s.gyroscope);
  m.accelerometer(s.accelerometer);
  m.rpy(s.rpy);
  m.temperature(s.temperature);
  return m;
}

g1::ImuState from_dds(const IMUState_& m) {
  return g1::ImuState{m.quaternion(), m.gyroscope(), m.accelerometer(), m.rpy(), m.temperature()};
}

}  // namespace

LowCmd_ to_dds(const g1::LowCmd& command) {
  LowCmd_ msg;
  msg.mode_pr(command.mode_pr);
  msg.mode_machine(command.mode_machine);
  for (std::size_t i = 0; i < g1::kMotorCount; ++i) msg.motor_cmd()[i] = to_dds(command.motor_cmd[i]);
  msg.reserve(command.reserve);
  msg.crc(command.crc);
  return msg;
}

g1::LowCmd from_dds(const LowCmd_& msg) {
  g1::LowCmd command;
  command.mode_pr = msg.mode_pr();
  command.mode_machine = msg.mode_machine();
  for (std::size_t i = 0; i < g1::kMotorCount; ++i) command.motor_cmd[i] = from_dds(msg.motor_cmd()[i]);
  command.reserve = msg.reserve();
  command.crc = msg.crc();
  return command;
}

LowState_ to_dds(const g1::LowState& state) {
  LowState_ msg;
  msg.version(state.version);
  msg.mode_pr(state.mode_pr);
  msg.mode_machine(state.mode_machine);
  msg.tick(state.tick);
  msg.imu_state(to_dds(state.imu_state));
  for (std::size_t i = 0; i < g1::kMotorCount; ++i) msg.motor_state()[i] = to_dds(state.motor_state[i]);
  msg.wireless_remote(state.wireless_remote);
  msg.reserve(state.reserve);
  msg.crc(state.crc);
  return msg;
}

g1::LowState from_dds(const LowState_& msg) {
  g1::LowState state;
  state.version = msg.version();
  state.mode_pr = msg.mode_pr();
  state.mode_machine = msg.mode_machine();
  state.tick = msg.tick();
  state.imu_state = from_dds(msg.imu_state());
  for (std::size_t i = 0; i < g1::kMotorCount; ++i) state.motor_state[i] = from_dds(msg.motor_state()[i]);
  state.wireless_remote = msg.wireless_remote();
  state.reserve = msg.reserve();
  state.crc = msg.crc();
  return state;
}

}  // namespace lapsurgie::devices::dds
