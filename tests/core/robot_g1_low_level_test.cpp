// The G1's LowCmd_/LowState_ C layouts and CRC against an independent
// implementation (tests/fixtures/g1/make_crc_vectors.py, struct.pack and a
// Python bit loop), and the LowState_ checks (docs/g1.md "Wire format").

#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"

namespace lapsurgie::robot::g1 {
namespace {

using nlohmann::json;

json load_vectors() {
  std::ifstream in(std::string(LAPSURGIE_G1_FIXTURES) + "/crc_vectors.json");
  EXPECT_TRUE(in.good()) << "cannot open " << LAPSURGIE_G1_FIXTURES << "/crc_vectors.json";
  return json::parse(in);
}

float f32(const json& j) { return static_cast<float>(j.get<double>()); }

template <typename T, std::size_t N>
void read_array(const json& j, std::array<T, N>& out) {
  ASSERT_EQ(j.size(), N);
  for (std::size_t i = 0; i < N; ++i) out[i] = j[i].get<T>();
}
template <std::size_t N>
void read_floats(const json& j, std::array<float, N>& out) {
  ASSERT_EQ(j.size(), N);
  for (std::size_t i = 0; i < N; ++i) out[i] = f32(j[i]);
}

LowCmd low_cmd_from(const json& j) {
  LowCmd msg;
  msg.mode_pr = j.at("mode_pr").get<std::uint8_t>();
  msg.mode_machine = j.at("mode_machine").get<std::uint8_t>();
  EXPECT_EQ(j.at("motor_cmd").size(), kMotorCount);
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    const json& c = j.at("motor_cmd")[m];
    msg.motor_cmd[m] = MotorCmd{c.at("mode").get<std::uint8_t>(), f32(c.at("q")), f32(c.at("dq")),
                                f32(c.at("tau")), f32(c.at("kp")), f32(c.at("kd")),
                                c.at("reserve").get<std::uint32_t>()};
  }
  read_array(j.at("reserve"), msg.reserve);
  msg.crc = j.at("crc").get<std::uint32_t>();
  return msg;
}

LowState low_state_from(const json& j) {
  LowState msg;
  read_array(j.at("version"), msg.version);
  msg.mode_pr = j.at("mode_pr").get<std::uint8_t>();
  msg.mode_machine = j.at("mode_machine").get<std::uint8_t>();
  msg.tick = j.at("tick").get<std::uint32_t>();
  const json& imu = j.at("imu_state");
  read_floats(imu.at("quaternion"), msg.imu_state.quaternion);
  read_floats(imu.at("gyroscope"), msg.imu_state.gyroscope);
  read_floats(imu.at("accelerometer"), msg.imu_state.accelerometer);
  read_floats(imu.at("rpy"), msg.imu_state.rpy);
  msg.imu_state.temperature = imu.at("temperature").get<std::int16_t>();
  EXPECT_EQ(j.at("motor_state").size(), kMotorCount);
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    const json& s = j.at("motor_state")[m];
    MotorState& out = msg.motor_state[m];
    out.mode = s.at("mode").get<std::uint8_t>();
    out.q = f32(s.at("q"));
    out.dq = f32(s.at("dq"));
    out.ddq = f32(s.at("ddq"));
    out.tau_est = f32(s.at("tau_est"));
    read_array(s.at("temperature"), out.temperature);
    out.vol = f32(s.at("vol"));
    read_array(s.at("sensor"), out.sensor);
    out.motorstate = s.at("motorstate").get<std::uint32_t>();
    read_array(s.at("reserve"), out.reserve);
  }
  read_array(j.at("wireless_remote"), msg.wireless_remote);
  read_array(j.at("reserve"), msg.reserve);
  msg.crc = j.at("crc").get<std::uint32_t>();
  return msg;
}

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

/// crc32_core over all words of a byte layout but the last (little endian words).
template <std::size_t N>
std::uint32_t crc_of_bytes(const std::array<std::uint8_t, N>& bytes) {
  std::vector<std::uint32_t> words(N / 4 - 1);
  for (std::size_t w = 0; w < words.size(); ++w) {
    words[w] = static_cast<std::uint32_t>(bytes[4 * w]) | static_cast<std::uint32_t>(bytes[4 * w + 1]) << 8 |
               static_cast<std::uint32_t>(bytes[4 * w + 2]) << 16 |
               static_cast<std::uint32_t>(bytes[4 * w + 3]) << 24;
  }
  return crc32_core(words);
}

template <std::size_t N>
void expect_same_bytes(const std::array<std::uint8_t, N>& actual, const std::vector<std::uint8_t>& expected) {
  ASSERT_EQ(expected.size(), N);
  for (std::size_t i = 0; i < N; ++i) {
    if (actual[i] != expected[i]) {
      ADD_FAILURE() << "first difference at byte " << i << ": " << int{actual[i]}
                    << " != " << int{expected[i]};
      return;
    }
  }
}

/// The padding bytes of the robot's C structs (docs/g1.md): 2 after
/// mode_machine, 3 after each motor's mode, 2 at the end of IMUState_.
std::vector<std::size_t> low_cmd_padding() {
  std::vector<std::size_t> at{2, 3};
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    for (std::size_t i = 1; i <= 3; ++i) at.push_back(4 + 28 * m + i);
  }
  return at;
}
std::vector<std::size_t> low_state_padding() {
  std::vector<std::size_t> at{10, 11, 16 + 54, 16 + 55};
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    for (std::size_t i = 1; i <= 3; ++i) at.push_back(72 + 56 * m + i);
  }
  return at;
}

/// Every field random (floats finite, any bit pattern), so no byte is zero by chance alone.
LowState random_low_state(std::mt19937_64& engine) {
  std::uniform_int_distribution<std::uint32_t> bits;
  auto u8 = [&] { return static_cast<std::uint8_t>(bits(engine)); };
  auto i16 = [&] { return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits(engine))); };
  auto f = [&] {
    std::uniform_real_distribution<float> value(-50.0F, 50.0F);
    return value(engine);
  };
  LowState msg;
  msg.version = {bits(engine), bits(engine)};
  msg.mode_pr = u8();
  msg.mode_machine = u8();
  msg.tick = bits(engine);
  msg.imu_state = ImuState{{f(), f(), f(), f()}, {f(), f(), f()}, {f(), f(), f()}, {f(), f(), f()}, i16()};
  for (MotorState& s : msg.motor_state) {
    s = MotorState{u8(), f(), f(), f(), f(), {i16(), i16()}, f(), {bits(engine), bits(engine)},
                   bits(engine), {bits(engine), bits(engine), bits(engine), bits(engine)}};
  }
  for (std::uint8_t& b : msg.wireless_remote) b = u8();
  for (std::uint32_t& r : msg.reserve) r = bits(engine);
  return msg;
}

LowCmd random_low_cmd(std::mt19937_64& engine) {
  std::uniform_int_distribution<std::uint32_t> bits;
  std::uniform_real_distribution<float> value(-50.0F, 50.0F);
  LowCmd msg;
  msg.mode_pr = static_cast<std::uint8_t>(bits(engine));
  msg.mode_machine = static_cast<std::uint8_t>(bits(engine));
  for (MotorCmd& c : msg.motor_cmd) {
    c = MotorCmd{static_cast<std::uint8_t>(bits(engine)), value(engine), value(engine), value(engine),
                 value(engine), value(engine), bits(engine)};
  }
  for (std::uint32_t& r : msg.reserve) r = bits(engine);
  return msg;
}

TEST(G1LowLevel, LayoutsHaveTheSizesOfTheRobotsCStructs) {
  static_assert(std::tuple_size_v<decltype(c_layout(LowCmd{}))> == 1004);
  static_assert(std::tuple_size_v<decltype(c_layout(LowState{}))> == 2092);
  EXPECT_EQ(kLowCmdSize, 1004u);
  EXPECT_EQ(kLowStateSize, 2092u);
  EXPECT_EQ(c_layout(LowCmd{}).size(), 1004u);
  EXPECT_EQ(c_layout(LowState{}).size(), 2092u);
}

TEST(G1LowLevel, Crc32CoreMatchesThePythonBitLoop) {
  // Literal values printed by make_crc_vectors.py.
  EXPECT_EQ(crc32_core(std::vector<std::uint32_t>{}), 0xFFFFFFFFu);  // start value, no final xor
  EXPECT_EQ(crc32_core(std::vector<std::uint32_t>{0}), 0xC704DD7Bu);
  EXPECT_EQ(crc32_core(std::vector<std::uint32_t>{1, 2, 3}), 0x64C51784u);
  const json vectors = load_vectors();
  ASSERT_GE(vectors.at("crc32_core").size(), 5u);
  for (const json& c : vectors.at("crc32_core")) {
    const auto words = c.at("words").get<std::vector<std::uint32_t>>();
    EXPECT_EQ(crc32_core(words), c.at("crc").get<std::uint32_t>()) << c.at("words").dump();
  }
}

TEST(G1LowLevel, LowCmdLayoutAndCrcMatchTheIndependentImplementation) {
  const json vectors = load_vectors();
  ASSERT_GE(vectors.at("low_cmd").size(), 6u);
  for (const json& c : vectors.at("low_cmd")) {
    SCOPED_TRACE(c.at("name").get<std::string>());
    LowCmd msg = low_cmd_from(c.at("msg"));
    expect_same_bytes(c_layout(msg), from_hex(c.at("layout_hex").get<std::string>()));
    const auto crc = c.at("crc").get<std::uint32_t>();
    EXPECT_EQ(compute_crc(msg), crc);
    // Unitree's CRC is not zlib's CRC-32 (reflected, final xor) over the same bytes.
    EXPECT_NE(crc, c.at("zlib_crc32").get<std::uint32_t>());
    seal(msg);
    EXPECT_EQ(msg.crc, crc);
  }
}

TEST(G1LowLevel, LowStateLayoutAndCrcMatchTheIndependentImplementation) {
  const json vectors = load_vectors();
  ASSERT_GE(vectors.at("low_state").size(), 5u);
  for (const json& c : vectors.at("low_state")) {
    SCOPED_TRACE(c.at("name").get<std::string>());
    LowState msg = low_state_from(c.at("msg"));
    expect_same_bytes(c_layout(msg), from_hex(c.at("layout_hex").get<std::string>()));
    const auto crc = c.at("crc").get<std::uint32_t>();
    EXPECT_EQ(compute_crc(msg), crc);
    EXPECT_NE(crc, c.at("zlib_crc32").get<std::uint32_t>());
    seal(msg);
    EXPECT_EQ(msg.crc, crc);
  }
}

TEST(G1LowLevel, CrcCoversEverythingButTheCrcMember) {
  auto engine = test::seeded_engine("G1LowLevel.CrcCoversEverythingButTheCrcMember", 15);
  LowCmd cmd = random_low_cmd(engine);
  const std::uint32_t cmd_crc = compute_crc(cmd);
  cmd.crc = ~cmd_crc;
  EXPECT_EQ(compute_crc(cmd), cmd_crc);
  EXPECT_EQ(crc_of_bytes(c_layout(cmd)), cmd_crc);
  LowState state = random_low_state(engine);
  const std::uint32_t state_crc = compute_crc(state);
  state.crc = 12345;
  EXPECT_EQ(compute_crc(state), state_crc);
  seal(state);
  EXPECT_EQ(state.crc, state_crc);
}

template <std::size_t N>
void expect_every_flip_changes_crc(std::array<std::uint8_t, N> bytes, std::mt19937_64& engine) {
  const std::uint32_t crc = crc_of_bytes(bytes);
  std::uniform_int_distribution<int> bit(0, 7);
  for (std::size_t i = 0; i + 4 < N; ++i) {  // every covered byte, one random bit of it
    const auto mask = static_cast<std::uint8_t>(1U << bit(engine));
    bytes[i] ^= mask;
    EXPECT_NE(crc_of_bytes(bytes), crc) << "byte " << i << " mask " << int{mask};
    bytes[i] ^= mask;
  }
}

TEST(G1LowLevel, AFlippedBitAnywhereChangesTheCrc) {
  auto engine = test::seeded_engine("G1LowLevel.AFlippedBitAnywhereChangesTheCrc", 16);
  expect_every_flip_changes_crc(c_layout(random_low_cmd(engine)), engine);
  expect_every_flip_changes_crc(c_layout(random_low_state(engine)), engine);
  // And through the fields: one bit of a float the controller uses.
  LowCmd cmd = random_low_cmd(engine);
  const std::uint32_t before = compute_crc(cmd);
  float& weight = cmd.motor_cmd[kWeightMotor].q;
  weight = std::bit_cast<float>(std::bit_cast<std::uint32_t>(weight) ^ 1U);
  EXPECT_NE(compute_crc(cmd), before);
}

TEST(G1LowLevel, PaddingIsZeroAndStrayPaddingWouldChangeTheCrc) {
  auto engine = test::seeded_engine("G1LowLevel.PaddingIsZeroAndStrayPaddingWouldChangeTheCrc", 17);
  const LowCmd cmd = random_low_cmd(engine);
  auto cmd_bytes = c_layout(cmd);
  EXPECT_EQ(low_cmd_padding().size(), 2 + 3 * kMotorCount);
  for (const std::size_t at : low_cmd_padding()) {
    EXPECT_EQ(cmd_bytes[at], 0) << "LowCmd_ padding byte " << at;
    cmd_bytes[at] = 0xA5;
    EXPECT_NE(crc_of_bytes(cmd_bytes), compute_crc(cmd)) << "LowCmd_ padding byte " << at;
    cmd_bytes[at] = 0;
  }
  EXPECT_EQ(crc_of_bytes(cmd_bytes), compute_crc(cmd));

  const LowState state = random_low_state(engine);
  auto state_bytes = c_layout(state);
  for (const std::size_t at : low_state_padding()) {
    EXPECT_EQ(state_bytes[at], 0) << "LowState_ padding byte " << at;
    state_bytes[at] = 0x5A;
    EXPECT_NE(crc_of_bytes(state_bytes), compute_crc(state)) << "LowState_ padding byte " << at;
    state_bytes[at] = 0;
  }
  EXPECT_EQ(crc_of_bytes(state_bytes), compute_crc(state));
}

// ---------------------------------------------------------------- checks

LowState valid_state(std::mt19937_64& engine) {
  LowState state = random_low_state(engine);
  state.mode_machine = kModeMachineG1_29DofRev10;
  seal(state);
  return state;
}

std::optional<std::string> problem(const LowState& state) {
  return lowstate_problem(state, kModeMachineG1_29DofRev10, "g1_29dof_rev_1_0");
}

TEST(G1LowStateProblem, ASealedStateOfTheRightVariantIsAccepted) {
  auto engine = test::seeded_engine("G1LowStateProblem.ASealedStateOfTheRightVariantIsAccepted", 18);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(problem(valid_state(engine)), std::nullopt);
  LowState zero;
  zero.mode_machine = kModeMachineG1_29DofRev10;
  seal(zero);
  EXPECT_EQ(problem(zero), std::nullopt);
}

TEST(G1LowStateProblem, ACrcMismatchNamesBothValues) {
  auto engine = test::seeded_engine("G1LowStateProblem.ACrcMismatchNamesBothValues", 19);
  LowState state = valid_state(engine);
  const std::uint32_t good = state.crc;
  char good_hex[16];
  std::snprintf(good_hex, sizeof good_hex, "0x%08X", static_cast<unsigned>(good));
  state.crc = 0x0000BEEF;
  EXPECT_EQ(problem(state), "LowState_ CRC mismatch: received 0x0000BEEF, computed " + std::string(good_hex));
  state.crc = good;
  state.motor_state[20].q += 0.5F;  // a changed value with the old CRC
  const auto p = problem(state);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(p->find("CRC mismatch: received " + std::string(good_hex)), std::string::npos) << *p;
}

TEST(G1LowStateProblem, AModeMachineMismatchNamesBothNumbersAndVariants) {
  auto engine = test::seeded_engine("G1LowStateProblem.AModeMachineMismatchNamesBothNumbersAndVariants", 20);
  LowState state = valid_state(engine);
  state.mode_machine = 4;
  seal(state);
  EXPECT_EQ(problem(state),
            "mode_machine 4 (unknown variant) does not match the URDF g1_29dof_rev_1_0 (mode_machine 5)");
  state.mode_machine = kModeMachineG1_29DofRev10;
  seal(state);
  EXPECT_EQ(lowstate_problem(state, 7, "g1_23dof"),
            "mode_machine 5 (g1_29dof_rev_1_0) does not match the URDF g1_23dof (mode_machine 7)");
}

TEST(G1LowStateProblem, ANonFiniteMotorValueIsRefusedWithItsName) {
  auto engine = test::seeded_engine("G1LowStateProblem.ANonFiniteMotorValueIsRefusedWithItsName", 21);
  std::uniform_int_distribution<std::size_t> motor(0, kMotorCount - 1);
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  for (const float bad : bad_values) {
    for (const char* field : {"q", "dq", "tau_est"}) {
      LowState state = valid_state(engine);
      const std::size_t m = motor(engine);
      MotorState& s = state.motor_state[m];
      (std::string(field) == "q" ? s.q : std::string(field) == "dq" ? s.dq : s.tau_est) = bad;
      seal(state);  // a well-formed message carrying a bad value
      EXPECT_EQ(problem(state), "motor_state[" + std::to_string(m) + "]." + field + " is not finite");
    }
  }
  // ddq and vol are not used by the controller: not checked.
  LowState state = valid_state(engine);
  state.motor_state[3].ddq = std::numeric_limits<float>::quiet_NaN();
  seal(state);
  EXPECT_EQ(problem(state), std::nullopt);
}

TEST(G1LowStateProblem, ANonFiniteImuValueIsRefusedWithItsName) {
  auto engine = test::seeded_engine("G1LowStateProblem.ANonFiniteImuValueIsRefusedWithItsName", 22);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto check = [&](const char* name, auto set) {
    LowState state = valid_state(engine);
    set(state.imu_state);
    seal(state);
    EXPECT_EQ(problem(state), std::string(name) + " is not finite");
  };
  check("imu_state.quaternion[0]", [&](ImuState& s) { s.quaternion[0] = nan; });
  check("imu_state.quaternion[3]", [&](ImuState& s) { s.quaternion[3] = nan; });
  const float inf = std::numeric_limits<float>::infinity();
  check("imu_state.gyroscope[1]", [&](ImuState& s) { s.gyroscope[1] = inf; });
  check("imu_state.accelerometer[2]", [&](ImuState& s) { s.accelerometer[2] = nan; });
  check("imu_state.rpy[0]", [&](ImuState& s) { s.rpy[0] = -inf; });
}

TEST(G1Variant, ModeMachineFiveIsTheTwentyNineDofRevisionOne) {
  EXPECT_EQ(variant_of_mode_machine(5), "g1_29dof_rev_1_0");
  EXPECT_EQ(mode_machine_of_variant("g1_29dof_rev_1_0"), std::optional<std::uint8_t>(5));
  EXPECT_EQ(variant_of_mode_machine(4), std::nullopt);
  EXPECT_EQ(variant_of_mode_machine(0), std::nullopt);
  EXPECT_EQ(mode_machine_of_variant("g1_23dof"), std::nullopt);
  EXPECT_EQ(mode_machine_of_variant(""), std::nullopt);
}

}  // namespace
}  // namespace lapsurgie::robot::g1
