#pragma once
// The data behind the live θ plots: a sliding window (10 s of loop time by
// default) of each arm's published θ1, θ2 and insertion, decimated into
// fixed buckets of loop time (10 ms by default, so ≤ 100 points per second
// per series however fast the loop runs). Each bucket keeps, per series, the
// sample of largest magnitude: a spike across the warning band or the limit
// survives decimation. Plain C++ (no Qt); SI inside, degrees/mm only in the
// CSV, which is for people.
//
// Gaps: a cycle carries θ only when its arm published a command. A bucket
// with no published cycle of that arm has no point for it, and segments()
// splits the arm's points where buckets are missing, so a chart can draw each
// run as its own line instead of joining across the gap.

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/teleop/telemetry.hpp"

namespace lapsurgie::ui::detail {

class PlotWindow {
 public:
  static constexpr double kDefaultSpan = 10.0;     ///< s of loop time
  static constexpr double kDefaultBucket = 0.010;  ///< s: 100 points/s per series

  /// One arm's extremes in one bucket, SI (rad, m).
  struct ArmPoint {
    double theta1 = 0.0;
    double theta2 = 0.0;
    double insertion = 0.0;
  };
  struct Bucket {
    std::int64_t index = 0;  ///< floor(t / bucket width)
    double t = 0.0;          ///< s, loop time of the bucket's first published record
    std::array<std::optional<ArmPoint>, 2> arms;  ///< by index_of(arm); none: not published
  };
  /// A point as a chart draws it: t in s, the rest SI.
  struct TimedPoint {
    double t = 0.0;
    ArmPoint value;
  };
  using Segment = std::vector<TimedPoint>;

  explicit PlotWindow(double span = kDefaultSpan, double bucket = kDefaultBucket);

  /// Records oldest first. A record older than the newest bucket's start
  /// (the loop clock restarted: a new session) clears the window first.
  void append(const std::vector<teleop::TelemetryRecord>& records);
  void clear();

  [[nodiscard]] double span() const { return span_; }
  [[nodiscard]] double bucket_width() const { return bucket_; }
  /// Loop time of the newest record seen (published or not): "now" of the plots.
  [[nodiscard]] std::optional<double> newest_time() const { return newest_t_; }
  /// Buckets in which at least one arm published, oldest first.
  [[nodiscard]] const std::deque<Bucket>& buckets() const { return buckets_; }
  /// The arm's points, split where a bucket has no published cycle of it.
  [[nodiscard]] std::vector<Segment> segments(teleop::Arm arm) const;

  /// The window as CSV: one row per bucket, t in s (loop time), then per arm
  /// θ1, θ2 in degrees and insertion in mm, empty where the arm did not publish.
  [[nodiscard]] std::string csv() const;
  static const char* csv_header();

 private:
  void add(const teleop::TelemetryRecord& record);
  void drop_old();

  double span_;
  double bucket_;
  std::optional<double> newest_t_;
  std::deque<Bucket> buckets_;
};

}  // namespace lapsurgie::ui::detail
