#include "settings_fields.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QGuiApplication>
#include <QKeySequenceEdit>
#include <QLineEdit>
#include <QLocale>
#include <QScreen>
#include <QSpinBox>
#include <cmath>
#include <string_view>
#include <utility>

#include "lapsurgie/video/sbs_layout.hpp"

namespace lapsurgie::ui::detail {
namespace {

// Far wider than any rule (dds.domain_id is [0, 232]): the parser refuses.
constexpr int kIntegerWidgetLimit = 999999;

QLocale number_locale(const QWidget* widget) {
  QLocale locale = widget->locale();
  locale.setNumberOptions(locale.numberOptions() | QLocale::OmitGroupSeparator);
  return locale;
}

QString format_number(const QLocale& locale, double value) {
  return locale.toString(value, 'g', QLocale::FloatingPointShortest);
}

// Integral values stay integers in the file ("loop_rate_hz": 1000).
Document json_number(double value) {
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (std::isfinite(value) && value == std::floor(value) && std::abs(value) < kExactIntegers) {
    return Document(static_cast<std::int64_t>(value));
  }
  return Document(value);
}

const Document* node_at(const Document& document, const std::string& pointer) {
  try {
    const Document::json_pointer where(pointer);
    return document.contains(where) ? &document.at(where) : nullptr;
  } catch (const nlohmann::json::exception&) {
    return nullptr;  // a parent of the wrong type: the parser names it
  }
}

// A cleared field removes its key, so the parser says what is missing.
void erase_at(Document& document, const std::string& pointer) {
  const Document::json_pointer where(pointer);
  const Document::json_pointer parent = where.parent_pointer();
  if (!document.contains(parent)) return;
  Document& container = document.at(parent);
  if (container.is_object()) {
    container.erase(where.back());
  } else if (container.is_array()) {
    document.at(where) = nullptr;
  }
}

QWidget* make_widget(FieldKind kind, QWidget* parent) {
  switch (kind) {
    case FieldKind::integer: {
      auto* spin = new QSpinBox(parent);
      spin->setRange(-kIntegerWidgetLimit, kIntegerWidgetLimit);
      return spin;
    }
    case FieldKind::boolean:
      return new QCheckBox(parent);
    case FieldKind::key:
      return new QKeySequenceEdit(parent);
    case FieldKind::choice:
    case FieldKind::screen:
      return new QComboBox(parent);
    case FieldKind::number:
    case FieldKind::text:
      break;
  }
  return new QLineEdit(parent);
}

// "HDMI-1 — 3840×1080" in physical pixels, what the display's own
// specification states; "800×600" for a screen without a name (offscreen).
QString describe_screen(const QScreen& screen) {
  const QSize pixels = screen.size() * screen.devicePixelRatio();
  const QString size = QStringLiteral("%1×%2").arg(pixels.width()).arg(pixels.height());
  return screen.name().isEmpty() ? size : QStringLiteral("%1 — %2").arg(screen.name(), size);
}

}  // namespace

void fill_screen_choices(QComboBox& combo, const QString& selected, const QScreen* leaving) {
  const QSignalBlocker quiet(combo);
  combo.clear();
  const QScreen* primary = QGuiApplication::primaryScreen();
  combo.addItem(primary != nullptr && primary != leaving
                    ? QObject::tr("Primary screen (%1)").arg(describe_screen(*primary))
                    : QObject::tr("Primary screen"),
                QString());
  bool connected = selected.isEmpty();
  for (const QScreen* screen : QGuiApplication::screens()) {
    if (screen == leaving || screen->name().isEmpty()) continue;  // only a name can be saved
    combo.addItem(describe_screen(*screen), screen->name());
    connected = connected || screen->name() == selected;
  }
  if (!connected) combo.addItem(QObject::tr("%1 (not connected)").arg(selected), selected);
  combo.setCurrentIndex(combo.findData(selected));
}

QString compact_text(const Document& value) {
  return QString::fromStdString(value.dump()).replace(QLatin1Char(','), QStringLiteral(", "));
}

Field::Field(FieldSpec spec, QWidget* parent) : spec_(std::move(spec)), widget_(make_widget(spec_.kind, parent)) {
  widget_->setObjectName(spec_.key);
  const QString unit = spec_.unit.isEmpty() ? QString() : QLatin1Char(' ') + spec_.unit;
  widget_->setToolTip(QStringLiteral("%1: %2%3").arg(spec_.key, spec_.rule, unit));
  if (auto* line = qobject_cast<QLineEdit*>(widget_)) line->setPlaceholderText(spec_.rule);
  if (spec_.kind == FieldKind::choice) {
    auto* combo = static_cast<QComboBox*>(widget_);
    for (const Choice& choice : spec_.choices) combo->addItem(choice.label, choice.word);
  }
  if (spec_.kind == FieldKind::screen) {
    // An HMD plugged in (or out) while the dialog is open appears at once;
    // the choice stays the one shown.
    auto* combo = static_cast<QComboBox*>(widget_);
    auto refill = [combo](const QScreen* leaving) {
      fill_screen_choices(*combo, combo->currentData().toString(), leaving);
    };
    QObject::connect(qGuiApp, &QGuiApplication::screenAdded, combo, [refill](QScreen*) { refill(nullptr); });
    QObject::connect(qGuiApp, &QGuiApplication::screenRemoved, combo, refill);
  }
}

QString Field::current_text() const {
  switch (spec_.kind) {
    case FieldKind::integer:
      return QString::number(static_cast<QSpinBox*>(widget_)->value());
    case FieldKind::boolean:
      return static_cast<QCheckBox*>(widget_)->isChecked() ? QStringLiteral("true") : QStringLiteral("false");
    case FieldKind::key:
      return static_cast<QKeySequenceEdit*>(widget_)->keySequence().toString(QKeySequence::PortableText);
    case FieldKind::choice:
    case FieldKind::screen:
      return static_cast<QComboBox*>(widget_)->currentData().toString();
    case FieldKind::number:
    case FieldKind::text:
      break;
  }
  return static_cast<QLineEdit*>(widget_)->text().trimmed();
}

void Field::set_text(const QString& text) {
  switch (spec_.kind) {
    case FieldKind::integer:
      static_cast<QSpinBox*>(widget_)->setValue(text.toInt());
      break;
    case FieldKind::boolean:
      static_cast<QCheckBox*>(widget_)->setChecked(text == QLatin1String("true"));
      break;
    case FieldKind::key:
      static_cast<QKeySequenceEdit*>(widget_)->setKeySequence(QKeySequence(text, QKeySequence::PortableText));
      break;
    case FieldKind::choice: {
      // A word the list does not know is shown as written; untouched, it
      // stays and the parser refuses it.
      auto* combo = static_cast<QComboBox*>(widget_);
      if (combo->findData(text) < 0) combo->addItem(QObject::tr("%1 (not a known value)").arg(text), text);
      combo->setCurrentIndex(combo->findData(text));
      break;
    }
    case FieldKind::screen:
      fill_screen_choices(*static_cast<QComboBox*>(widget_), text);
      break;
    case FieldKind::number:
    case FieldKind::text:
      static_cast<QLineEdit*>(widget_)->setText(text);
      break;
  }
  shown_text_ = current_text();
}

std::optional<double> Field::parsed_number() const {
  const QString text = current_text();
  bool ok = false;
  double value = number_locale(widget_).toDouble(text, &ok);
  if (!ok) value = QLocale::c().toDouble(text, &ok);  // "0.3" also in a comma locale
  if (!ok) return std::nullopt;
  return value;
}

void Field::show_value(const Document& document) {
  const Document* node = node_at(document, spec_.pointer);
  if (node == nullptr) {
    set_text(spec_.fallback);
  } else if (spec_.kind == FieldKind::number && node->is_number()) {
    set_text(format_number(number_locale(widget_), node->get<double>()));
  } else if (spec_.kind == FieldKind::integer && node->is_number()) {
    set_text(QString::number(std::lround(node->get<double>())));
  } else if ((spec_.kind == FieldKind::text || spec_.kind == FieldKind::choice) && node->is_string()) {
    set_text(QString::fromStdString(node->get<std::string>()));
  } else {
    // A value of the wrong type is shown as written; untouched, it stays and the parser refuses it.
    set_text(compact_text(*node));
  }
}

void Field::show_preference(const Preferences& preferences) {
  const QString& key = spec_.key;
  if (key == QLatin1String("preferences.warning_band_deg")) {
    set_text(format_number(number_locale(widget_), preferences.warning_band_deg));
  } else if (key == QLatin1String("preferences.clutch_key")) {
    set_text(preferences.clutch_key.toString(QKeySequence::PortableText));
  } else if (key == QLatin1String("preferences.operator_present_key")) {
    set_text(preferences.operator_present_key.toString(QKeySequence::PortableText));
  } else if (key == QLatin1String("preferences.camera_key")) {
    set_text(preferences.camera_key.toString(QKeySequence::PortableText));
  } else if (key == QLatin1String("preferences.hmd_screen")) {
    set_text(preferences.hmd_screen);
  } else if (key == QLatin1String("preferences.hmd_sbs_mode")) {
    const std::string_view mode = video::to_string(preferences.hmd_sbs_mode);
    set_text(QString::fromUtf8(mode.data(), static_cast<qsizetype>(mode.size())));
  } else if (key == QLatin1String("preferences.hud_disparity_px")) {
    set_text(QString::number(preferences.hud_disparity_px));
  }
}

std::optional<QString> Field::write_value(Document& document) const {
  const QString text = current_text();
  if (text == shown_text_) return std::nullopt;  // untouched: the document keeps its own digits
  auto problem = [this](const QString& why) { return QStringLiteral("key '%1': %2").arg(spec_.key, why); };
  try {
    if (text.isEmpty()) {
      erase_at(document, spec_.pointer);
      return std::nullopt;
    }
    const Document::json_pointer where(spec_.pointer);
    switch (spec_.kind) {
      case FieldKind::number: {
        const std::optional<double> value = parsed_number();
        if (!value) return problem(QStringLiteral("not a number (got '%1')").arg(text));
        document[where] = json_number(*value);
        break;
      }
      case FieldKind::integer:
        document[where] = static_cast<QSpinBox*>(widget_)->value();
        break;
      case FieldKind::boolean:
        document[where] = static_cast<QCheckBox*>(widget_)->isChecked();
        break;
      case FieldKind::text:
      case FieldKind::choice:
      case FieldKind::key:
      case FieldKind::screen:
        document[where] = text.toStdString();
        break;
    }
  } catch (const nlohmann::json::exception& error) {
    return problem(QStringLiteral("cannot be set in this document (%1)").arg(QString::fromUtf8(error.what())));
  }
  return std::nullopt;
}

std::optional<QString> Field::write_preference(Preferences& preferences) const {
  const QString& key = spec_.key;
  if (key == QLatin1String("preferences.warning_band_deg")) {
    const std::optional<double> value = parsed_number();
    if (!value) return QStringLiteral("key '%1': not a number (got '%2')").arg(key, current_text());
    preferences.warning_band_deg = *value;
    return std::nullopt;
  }
  if (key == QLatin1String("preferences.hmd_screen")) {
    preferences.hmd_screen = current_text();
    return std::nullopt;
  }
  if (key == QLatin1String("preferences.hmd_sbs_mode")) {
    const auto mode = video::sbs_mode_from_string(current_text().toStdString());
    if (!mode) return QStringLiteral("key '%1': must be \"full\" or \"half\" (got '%2')").arg(key, current_text());
    preferences.hmd_sbs_mode = *mode;
    return std::nullopt;
  }
  if (key == QLatin1String("preferences.hud_disparity_px")) {
    preferences.hud_disparity_px = static_cast<QSpinBox*>(widget_)->value();
    return std::nullopt;
  }
  const QKeySequence sequence = static_cast<QKeySequenceEdit*>(widget_)->keySequence();
  if (key == QLatin1String("preferences.clutch_key")) preferences.clutch_key = sequence;
  if (key == QLatin1String("preferences.operator_present_key")) preferences.operator_present_key = sequence;
  if (key == QLatin1String("preferences.camera_key")) preferences.camera_key = sequence;
  return std::nullopt;
}

void Field::set_invalid(bool invalid) {
  widget_->setProperty("invalid", invalid);
  widget_->setStyleSheet(invalid ? QStringLiteral("border: 2px solid #c62828;") : QString());
}

}  // namespace lapsurgie::ui::detail
