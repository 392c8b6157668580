#include <algorithm>
#include <cmath>

#include "display_format.hpp"
#include "lapsurgie/ui/link_panel.hpp"

namespace lapsurgie::ui {

void LinkFigures::add(const teleop::TelemetryRecord& record) {
  if (!window_.empty() && record.t < window_.back().t) window_.clear();
  window_.push_back({record.t, record.cycle, record.lateness});
  while (window_.front().t < record.t - window_s_) window_.pop_front();
  latest_ = record;
}

void LinkFigures::add(const std::vector<teleop::TelemetryRecord>& records) {
  for (const teleop::TelemetryRecord& record : records) add(record);
}

std::optional<double> LinkFigures::loop_rate_hz() const {
  if (window_.size() < 2) return std::nullopt;
  const double span = window_.back().t - window_.front().t;
  if (!(span > 0.0) || window_.back().cycle <= window_.front().cycle) return std::nullopt;
  return static_cast<double>(window_.back().cycle - window_.front().cycle) / span;
}

std::optional<double> LinkFigures::lateness_p99_s() const {
  if (window_.empty()) return std::nullopt;
  std::vector<double> lateness;
  lateness.reserve(window_.size());
  for (const Sample& sample : window_) lateness.push_back(sample.lateness);
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(lateness.size())));
  const auto nth = lateness.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(rank, 1) - 1);
  std::nth_element(lateness.begin(), nth, lateness.end());
  return *nth;
}

namespace {

QString age_text(double age_s, const QLocale& locale) {
  if (age_s < 0.0) return QObject::tr("no sample yet");
  return detail::fixed(locale, age_s * 1000.0, 0) + QStringLiteral(" ms");
}

}  // namespace

QString robot_link_text(const teleop::ArmTelemetry& arm, const QLocale& locale) {
  return QStringLiteral("%1 · %2").arg(arm.robot_link_up ? QObject::tr("up") : QObject::tr("DOWN"),
                                       age_text(arm.measured_age, locale));
}

QString master_text(const teleop::ArmTelemetry& arm, const QLocale& locale) {
  return QStringLiteral("%1 · %2").arg(arm.master_fresh ? QObject::tr("fresh") : QObject::tr("STALE"),
                                       age_text(arm.master_age, locale));
}

}  // namespace lapsurgie::ui
