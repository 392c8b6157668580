// The devices' exception boundary: what it reports, how it counts, and that
// nothing escapes it (not even from a handler that throws).
#include "lapsurgie/devices/internal_error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace lapsurgie::devices {
namespace {

TEST(InternalError, GuardedCallReportsWhereAndWhatAndCounts) {
  std::vector<std::string> reported;
  set_internal_error_handler([&](const std::string& what) { reported.push_back(what); });
  const std::uint64_t before = internal_error_count();
  EXPECT_TRUE(run_guarded("test boundary", [] {}));
  EXPECT_FALSE(run_guarded("test boundary", [] { throw std::runtime_error("boom"); }));
  EXPECT_FALSE(run_guarded("other boundary", [] { throw 42; }));
  try {
    throw std::logic_error("inner");
  } catch (...) {
    report_current_exception("DDS listener (sample)", "rt/MTML/measured_cp");
  }
  set_internal_error_handler({});
  ASSERT_EQ(reported.size(), 3u);
  EXPECT_EQ(reported[0], "test boundary: boom");
  EXPECT_EQ(reported[1], "other boundary: an exception that is not a std::exception");
  EXPECT_EQ(reported[2], "DDS listener (sample) rt/MTML/measured_cp: inner");
  EXPECT_EQ(internal_error_count(), before + 3);
}

TEST(InternalError, AThrowingHandlerDoesNotEscapeAndTheDefaultWritesToStderr) {
  set_internal_error_handler([](const std::string&) { throw std::runtime_error("handler broke"); });
  const std::uint64_t before = internal_error_count();
  EXPECT_FALSE(run_guarded("test boundary", [] { throw std::runtime_error("first"); }));
  set_internal_error_handler({});
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(run_guarded("test boundary", [] { throw std::runtime_error("second"); }));
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("internal error: test boundary: second"), std::string::npos) << err;
  EXPECT_EQ(internal_error_count(), before + 2);
}

}  // namespace
}  // namespace lapsurgie::devices
