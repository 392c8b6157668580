#include "lapsurgie/ui/preferences.hpp"

#include <QDir>
#include <QSettings>
#include <QStandardPaths>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "lapsurgie/video/sbs_layout.hpp"

namespace lapsurgie::ui {
namespace {

constexpr double kMinBandDeg = 1.0;
constexpr double kMaxBandDeg = 89.0;

std::optional<QString> check_key(const QKeySequence& key, const QString& name) {
  if (key.isEmpty()) return QStringLiteral("%1: must be a key").arg(name);
  if (key.count() != 1) return QStringLiteral("%1: must be a single key (got '%2')").arg(name, key.toString());
  if (key[0].keyboardModifiers() != Qt::NoModifier) {
    return QStringLiteral("%1: must be a key without modifiers (got '%2')").arg(name, key.toString());
  }
  return std::nullopt;
}

}  // namespace

std::optional<QString> Preferences::validate() const {
  if (!(std::isfinite(warning_band_deg) && warning_band_deg >= kMinBandDeg && warning_band_deg <= kMaxBandDeg)) {
    return QStringLiteral("plots/warning_band_deg: must be %1–%2 degrees (got %3)")
        .arg(kMinBandDeg)
        .arg(kMaxBandDeg)
        .arg(warning_band_deg);
  }
  const std::array<std::pair<const QKeySequence*, QString>, 3> keys{{
      {&clutch_key, QStringLiteral("pedals/clutch_key")},
      {&operator_present_key, QStringLiteral("pedals/operator_present_key")},
      {&camera_key, QStringLiteral("pedals/camera_key")},
  }};
  for (const auto& [key, name] : keys) {
    if (auto problem = check_key(*key, name)) return problem;
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    for (std::size_t j = i + 1; j < keys.size(); ++j) {
      if (*keys[i].first == *keys[j].first) {
        return QStringLiteral("%1: '%2' is already %3").arg(keys[j].second, keys[j].first->toString(), keys[i].second);
      }
    }
  }
  if (hud_disparity_px < kMinHudDisparityPx || hud_disparity_px > kMaxHudDisparityPx) {
    return QStringLiteral("hmd/hud_disparity_px: must be an integer in %1–%2 px (got %3)")
        .arg(kMinHudDisparityPx)
        .arg(kMaxHudDisparityPx)
        .arg(hud_disparity_px);
  }
  return std::nullopt;
}

Preferences Preferences::load(QSettings& settings, QString* warning) {
  Preferences stored;
  const Preferences defaults;
  stored.warning_band_deg = settings.value(QStringLiteral("plots/warning_band_deg"), defaults.warning_band_deg).toDouble();
  auto key = [&settings](const char* name, const QKeySequence& fallback) {
    const QVariant value = settings.value(QLatin1String(name));
    return value.isValid() ? QKeySequence(value.toString(), QKeySequence::PortableText) : fallback;
  };
  stored.clutch_key = key("pedals/clutch_key", defaults.clutch_key);
  stored.operator_present_key = key("pedals/operator_present_key", defaults.operator_present_key);
  stored.camera_key = key("pedals/camera_key", defaults.camera_key);
  stored.hmd_screen = settings.value(QStringLiteral("hmd/screen"), defaults.hmd_screen).toString();

  // A word or a number that does not read is refused like a value out of its
  // range: never quietly replaced by a default that looks like a choice.
  std::optional<QString> problem;
  const QVariant mode = settings.value(QStringLiteral("hmd/sbs_mode"));
  if (mode.isValid()) {
    const auto parsed = video::sbs_mode_from_string(mode.toString().toStdString());
    if (parsed) {
      stored.hmd_sbs_mode = *parsed;
    } else {
      problem = QStringLiteral("hmd/sbs_mode: must be \"full\" or \"half\" (got \"%1\")").arg(mode.toString());
    }
  }
  const QVariant disparity = settings.value(QStringLiteral("hmd/hud_disparity_px"));
  if (disparity.isValid()) {
    bool ok = false;
    const int value = disparity.toInt(&ok);
    if (ok) {
      stored.hud_disparity_px = value;
    } else if (!problem) {
      problem = QStringLiteral("hmd/hud_disparity_px: must be an integer in %1–%2 px (got '%3')")
                    .arg(kMinHudDisparityPx)
                    .arg(kMaxHudDisparityPx)
                    .arg(disparity.toString());
    }
  }
  if (!problem) problem = stored.validate();
  if (problem) {
    if (warning) *warning = QStringLiteral("%1: stored preferences ignored: %2").arg(settings.fileName(), *problem);
    return defaults;
  }
  return stored;
}

void Preferences::save(QSettings& settings) const {
  settings.setValue(QStringLiteral("plots/warning_band_deg"), warning_band_deg);
  settings.setValue(QStringLiteral("pedals/clutch_key"), clutch_key.toString(QKeySequence::PortableText));
  settings.setValue(QStringLiteral("pedals/operator_present_key"),
                    operator_present_key.toString(QKeySequence::PortableText));
  settings.setValue(QStringLiteral("pedals/camera_key"), camera_key.toString(QKeySequence::PortableText));
  settings.setValue(QStringLiteral("hmd/screen"), hmd_screen);
  const std::string_view mode = video::to_string(hmd_sbs_mode);
  settings.setValue(QStringLiteral("hmd/sbs_mode"),
                    QString::fromUtf8(mode.data(), static_cast<qsizetype>(mode.size())));
  settings.setValue(QStringLiteral("hmd/hud_disparity_px"), hud_disparity_px);
}

QString user_config_path() {
  // GenericConfigLocation is $XDG_CONFIG_HOME or ~/.config on Linux.
  const QString base = QStandardPaths::writableLocation(QStandardPaths::GenericConfigLocation);
  return QDir(base).filePath(QStringLiteral("lapsurgie-console/console.json"));
}

}  // namespace lapsurgie::ui
