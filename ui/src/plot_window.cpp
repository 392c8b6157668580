#include "plot_window.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

namespace lapsurgie::ui::detail {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kMillimetresPerMetre = 1000.0;

void keep_larger_magnitude(double& kept, double candidate) {
  if (std::abs(candidate) > std::abs(kept)) kept = candidate;
}

// Locale-independent (a CSV is for machines too): always '.' as the decimal point.
void append_fixed(std::string& out, double value, int decimals) {
  char text[64];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, decimals);
  if (error == std::errc{}) out.append(text, end);
}

}  // namespace

PlotWindow::PlotWindow(double span, double bucket) : span_(span), bucket_(bucket) {}

void PlotWindow::clear() {
  buckets_.clear();
  newest_t_.reset();
}

void PlotWindow::append(const std::vector<teleop::TelemetryRecord>& records) {
  for (const teleop::TelemetryRecord& record : records) add(record);
  drop_old();
}

void PlotWindow::add(const teleop::TelemetryRecord& record) {
  if (!std::isfinite(record.t)) return;
  if (newest_t_ && record.t < *newest_t_) clear();  // the loop clock restarted
  newest_t_ = record.t;

  const auto index = static_cast<std::int64_t>(std::floor(record.t / bucket_));
  const bool any_published = record.arms[0].published || record.arms[1].published;
  if (buckets_.empty() || buckets_.back().index != index) {
    if (!any_published) return;
    buckets_.push_back(Bucket{index, record.t, {}});
  }
  Bucket& bucket = buckets_.back();
  for (teleop::Arm arm : teleop::kArms) {
    const teleop::ArmTelemetry& in = record.arms[teleop::index_of(arm)];
    if (!in.published) continue;
    std::optional<ArmPoint>& kept = bucket.arms[teleop::index_of(arm)];
    if (!kept) {
      kept = ArmPoint{in.theta1, in.theta2, in.insertion};
      continue;
    }
    keep_larger_magnitude(kept->theta1, in.theta1);
    keep_larger_magnitude(kept->theta2, in.theta2);
    keep_larger_magnitude(kept->insertion, in.insertion);
  }
}

void PlotWindow::drop_old() {
  if (!newest_t_) return;
  const double oldest_kept = *newest_t_ - span_;
  while (!buckets_.empty() && buckets_.front().t < oldest_kept) buckets_.pop_front();
}

std::vector<PlotWindow::Segment> PlotWindow::segments(teleop::Arm arm) const {
  std::vector<Segment> runs;
  std::optional<std::int64_t> previous_index;
  for (const Bucket& bucket : buckets_) {
    const std::optional<ArmPoint>& point = bucket.arms[teleop::index_of(arm)];
    if (!point) {
      previous_index.reset();
      continue;
    }
    if (!previous_index || bucket.index != *previous_index + 1) runs.emplace_back();
    runs.back().push_back(TimedPoint{bucket.t, *point});
    previous_index = bucket.index;
  }
  return runs;
}

const char* PlotWindow::csv_header() {
  return "t_s,left_theta1_deg,left_theta2_deg,left_insertion_mm,"
         "right_theta1_deg,right_theta2_deg,right_insertion_mm";
}

std::string PlotWindow::csv() const {
  std::string out = csv_header();
  out += '\n';
  for (const Bucket& bucket : buckets_) {
    append_fixed(out, bucket.t, 6);
    for (teleop::Arm arm : teleop::kArms) {
      const std::optional<ArmPoint>& point = bucket.arms[teleop::index_of(arm)];
      if (!point) {
        out += ",,,";
        continue;
      }
      out += ',';
      append_fixed(out, point->theta1 * kDegreesPerRadian, 4);
      out += ',';
      append_fixed(out, point->theta2 * kDegreesPerRadian, 4);
      out += ',';
      append_fixed(out, point->insertion * kMillimetresPerMetre, 3);
    }
    out += '\n';
  }
  return out;
}

}  // namespace lapsurgie::ui::detail
