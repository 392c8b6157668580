#pragma once
// The keyboard stand-in of the foot pedals: an application-wide event
// filter that holds a pedal pressed while its configured key is held
// (Preferences::clutch_key, …). Auto-repeat is ignored and the keys are
// consumed. When the application loses focus every pedal is released: a key
// released in another window never reaches us, and a stuck "operator
// present" would be unsafe. It only reports; the main window forwards
// pedalsChanged to ConsoleControl::set_keyboard_pedals.

#include <QKeySequence>
#include <QObject>
#include <QString>
#include <array>

#include "lapsurgie/teleop/types.hpp"
#include "lapsurgie/ui/preferences.hpp"

class QKeyEvent;

namespace lapsurgie::ui {

enum class Pedal { clutch, operator_present, camera };
inline constexpr std::array<Pedal, 3> kPedals{Pedal::clutch, Pedal::operator_present, Pedal::camera};

/// "Clutch", "Operator present", "Camera".
QString pedal_name(Pedal pedal);
[[nodiscard]] QKeySequence pedal_key(const Preferences& preferences, Pedal pedal);
[[nodiscard]] bool pedal_pressed(const teleop::Pedals& pedals, Pedal pedal);
/// "Clutch [F6]": the pedal and the key that stands in for it.
QString pedal_label(const Preferences& preferences, Pedal pedal);

class KeyboardPedals : public QObject {
  Q_OBJECT

 public:
  explicit KeyboardPedals(const Preferences& preferences, QObject* parent = nullptr);
  ~KeyboardPedals() override;
  KeyboardPedals(const KeyboardPedals&) = delete;
  KeyboardPedals& operator=(const KeyboardPedals&) = delete;

  /// New keys; pedals held under the old keys are released (their key's
  /// release would no longer be recognised).
  void setPreferences(const Preferences& preferences);
  [[nodiscard]] teleop::Pedals pedals() const { return pedals_; }

 public slots:
  /// Releases every pressed pedal (and signals if one was pressed).
  void releaseAll();

 signals:
  void pedalsChanged(const lapsurgie::teleop::Pedals& pedals);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  [[nodiscard]] bool is_key_of(Pedal pedal, const QKeyEvent& key_event) const;
  [[nodiscard]] bool is_pedal_key(const QKeyEvent& key_event) const;
  /// Whether the key is a pedal key (then consumed); presses/releases the pedal.
  bool handle_key(const QKeyEvent& key_event, bool pressed);
  void set_pedal(Pedal pedal, bool pressed);

  Preferences preferences_;
  teleop::Pedals pedals_;
};

}  // namespace lapsurgie::ui
