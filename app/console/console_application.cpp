#include "console_application.hpp"

#include <cstdio>
#include <exception>

namespace lapsurgie::app {

bool ConsoleApplication::notify(QObject* receiver, QEvent* event) {
  try {
    return QApplication::notify(receiver, event);
  } catch (const std::exception& error) {
    report(std::string("exception in the window's event handling: ") + error.what());
  } catch (...) {
    report("unknown exception in the window's event handling");
  }
  return false;  // the event counts as not handled
}

void ConsoleApplication::report(const std::string& what) noexcept {
  std::fprintf(stderr, "lapsurgie-console: internal error: %s\n", what.c_str());
  try {
    if (on_exception_) on_exception_(what);
  } catch (...) {
    std::fprintf(stderr, "lapsurgie-console: the internal error could not be reported\n");
  }
}

ConsoleApplication* console_application() {
  return dynamic_cast<ConsoleApplication*>(QCoreApplication::instance());
}

}  // namespace lapsurgie::app
