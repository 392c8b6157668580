#pragma once
// --screenshot DIR: the window as the operator sees it, for reviewers and
// the screenshot tests (docs/gui.md). Once both arms have been engaged for
// kEngagedFor (or when the window closes, if they never were), it writes
//   DIR/window.png      the main window,
//   DIR/hmd.png         the HMD window, when it is open,
//   DIR/window.json     the screen, the window's geometry, the layout audit
//                       (ui/layout_audit.hpp), each arm column's state word
//                       and the sizes of the centre's parts.
// Nothing here changes what the console does.

#include <QObject>
#include <QString>
#include <optional>

namespace lapsurgie::ui {
class ConsolePanels;
class MainWindow;
struct TelemetryBatch;
}  // namespace lapsurgie::ui

namespace lapsurgie::app {

class WindowScreenshot : public QObject {
 public:
  static constexpr double kEngagedFor = 2.0;  ///< s of loop time with both arms engaged

  WindowScreenshot(QString directory, ui::MainWindow& window, ui::ConsolePanels* panels);

  /// Writes the files now (once); `why` goes into window.json.
  void take(const QString& why);
  [[nodiscard]] bool taken() const { return taken_; }

 private:
  void follow(const ui::TelemetryBatch& batch);

  QString directory_;
  ui::MainWindow& window_;
  std::optional<double> engaged_since_;
  bool taken_ = false;
};

}  // namespace lapsurgie::app
