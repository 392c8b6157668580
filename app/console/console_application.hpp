#pragma once
// The window console's QApplication, with the last exception boundary: an
// exception that escaped an event handler (a slot, a timer, a paint) is
// caught in notify() instead of unwinding through Qt's event loop, which is
// not exception-safe. The handler tells the loop (internal_error: nothing
// new is published until acknowledged) and the window; the console runs on.

#include <QApplication>
#include <functional>
#include <string>

namespace lapsurgie::app {

class ConsoleApplication final : public QApplication {
 public:
  ConsoleApplication(int& argc, char** argv) : QApplication(argc, argv) {}

  bool notify(QObject* receiver, QEvent* event) override;
  /// GUI thread; empty: only stderr hears it. Reset before what it captures goes.
  void set_on_exception(std::function<void(const std::string&)> handler) { on_exception_ = std::move(handler); }

 private:
  void report(const std::string& what) noexcept;

  std::function<void(const std::string&)> on_exception_;
};

/// The running ConsoleApplication, or null (headless, a test's QApplication).
ConsoleApplication* console_application();

}  // namespace lapsurgie::app
