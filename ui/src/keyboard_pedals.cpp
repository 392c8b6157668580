#include "lapsurgie/ui/keyboard_pedals.hpp"

#include <QCoreApplication>
#include <QGuiApplication>
#include <QKeyEvent>
#include <algorithm>

namespace lapsurgie::ui {

QString pedal_name(Pedal pedal) {
  switch (pedal) {
    case Pedal::clutch: return QObject::tr("Clutch");
    case Pedal::operator_present: return QObject::tr("Operator present");
    case Pedal::camera: return QObject::tr("Camera");
  }
  return QObject::tr("Camera");
}

QKeySequence pedal_key(const Preferences& preferences, Pedal pedal) {
  switch (pedal) {
    case Pedal::clutch: return preferences.clutch_key;
    case Pedal::operator_present: return preferences.operator_present_key;
    case Pedal::camera: return preferences.camera_key;
  }
  return preferences.camera_key;
}

bool pedal_pressed(const teleop::Pedals& pedals, Pedal pedal) {
  switch (pedal) {
    case Pedal::clutch: return pedals.clutch;
    case Pedal::operator_present: return pedals.operator_present;
    case Pedal::camera: return pedals.camera;
  }
  return pedals.camera;
}

QString pedal_label(const Preferences& preferences, Pedal pedal) {
  return QStringLiteral("%1 [%2]").arg(pedal_name(pedal),
                                       pedal_key(preferences, pedal).toString(QKeySequence::NativeText));
}

KeyboardPedals::KeyboardPedals(const Preferences& preferences, QObject* parent)
    : QObject(parent), preferences_(preferences) {
  QCoreApplication::instance()->installEventFilter(this);
}

KeyboardPedals::~KeyboardPedals() {
  if (QCoreApplication* app = QCoreApplication::instance()) app->removeEventFilter(this);
  // Nothing will report the release of a key held now: release it here.
  releaseAll();
}

void KeyboardPedals::setPreferences(const Preferences& preferences) {
  releaseAll();
  preferences_ = preferences;
}

void KeyboardPedals::releaseAll() {
  if (!pedals_.clutch && !pedals_.operator_present && !pedals_.camera) return;
  pedals_ = teleop::Pedals{};
  emit pedalsChanged(pedals_);
}

void KeyboardPedals::set_pedal(Pedal pedal, bool pressed) {
  bool& held = pedal == Pedal::clutch             ? pedals_.clutch
               : pedal == Pedal::operator_present ? pedals_.operator_present
                                                  : pedals_.camera;
  if (held == pressed) return;
  held = pressed;
  emit pedalsChanged(pedals_);
}

bool KeyboardPedals::is_key_of(Pedal pedal, const QKeyEvent& key_event) const {
  const QKeySequence key = pedal_key(preferences_, pedal);
  // Only the key counts: a pedal still works with Shift held by chance.
  return !key.isEmpty() && key[0].key() == static_cast<Qt::Key>(key_event.key());
}

bool KeyboardPedals::is_pedal_key(const QKeyEvent& key_event) const {
  return std::any_of(kPedals.begin(), kPedals.end(),
                     [&](Pedal pedal) { return is_key_of(pedal, key_event); });
}

bool KeyboardPedals::handle_key(const QKeyEvent& key_event, bool pressed) {
  if (!is_pedal_key(key_event)) return false;
  if (key_event.isAutoRepeat()) return true;  // held is held: repeats change nothing
  for (Pedal pedal : kPedals) {
    if (is_key_of(pedal, key_event)) set_pedal(pedal, pressed);
  }
  return true;
}

bool KeyboardPedals::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::KeyPress:
      return handle_key(*static_cast<QKeyEvent*>(event), true);
    case QEvent::KeyRelease:
      return handle_key(*static_cast<QKeyEvent*>(event), false);
    case QEvent::ShortcutOverride:
      // Claim the pedal keys before any shortcut can take them.
      if (is_pedal_key(*static_cast<QKeyEvent*>(event))) {
        event->accept();
        return true;
      }
      break;
    case QEvent::ApplicationDeactivate:
      releaseAll();
      break;
    case QEvent::ApplicationStateChange:
      if (static_cast<QApplicationStateChangeEvent*>(event)->applicationState() != Qt::ApplicationActive) {
        releaseAll();
      }
      break;
    default:
      break;
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace lapsurgie::ui
