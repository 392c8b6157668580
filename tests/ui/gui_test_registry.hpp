#pragma once
// One Qt Test binary for all GUI tests (few, fast binaries): each test class
// registers itself here by name, and CTest runs one class per test:
//   lapsurgie_gui_tests <ClassName> [QTest options]
#include <QObject>
#include <QString>
#include <functional>
#include <map>
#include <memory>

namespace lapsurgie::gui_test {

using Factory = std::function<std::unique_ptr<QObject>()>;
std::map<QString, Factory>& registry();

struct Registration {
  Registration(const char* name, Factory factory);
};

/// Directory for test artefacts (screenshots, exports): $LAPSURGIE_TEST_ARTIFACTS
/// or the system temporary directory; created if missing.
QString artifacts_dir();

}  // namespace lapsurgie::gui_test

/// In the test's .cpp, after the class: LAPSURGIE_GUI_TEST(PlotsTest)
#define LAPSURGIE_GUI_TEST(Class)                                                     \
  static const ::lapsurgie::gui_test::Registration registration_##Class{              \
      #Class, [] { return std::unique_ptr<QObject>(std::make_unique<Class>()); }};
