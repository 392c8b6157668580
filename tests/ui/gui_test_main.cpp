// The GUI test runner: runs the registered Qt Test class named by argv[1].
#include <QApplication>
#include <QDir>
#include <QSettings>
#include <QTemporaryDir>
#include <QtTest>
#include <cstdio>
#include <vector>

#include "gui_test_registry.hpp"

namespace lapsurgie::gui_test {

std::map<QString, Factory>& registry() {
  static std::map<QString, Factory> classes;
  return classes;
}

Registration::Registration(const char* name, Factory factory) {
  registry().emplace(QString::fromLatin1(name), std::move(factory));
}

QString artifacts_dir() {
  QString dir = qEnvironmentVariable("LAPSURGIE_TEST_ARTIFACTS");
  if (dir.isEmpty()) dir = QDir::temp().filePath(QStringLiteral("lapsurgie-test-artifacts"));
  QDir().mkpath(dir);
  return dir;
}

}  // namespace lapsurgie::gui_test

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  // Settings written by tests (layout, preferences) go to a scratch folder,
  // never the user's, and start empty each run.
  QCoreApplication::setOrganizationName(QStringLiteral("lapsurgie-gui-tests"));
  QCoreApplication::setApplicationName(QStringLiteral("lapsurgie-gui-tests"));
  const QTemporaryDir settings_dir;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir.path());
  const auto& classes = lapsurgie::gui_test::registry();
  if (argc < 2 || !classes.count(QString::fromLocal8Bit(argv[1]))) {
    std::fprintf(stderr, "usage: %s <test class> [QTest options]\nclasses:", argv[0]);
    for (const auto& [name, factory] : classes) std::fprintf(stderr, " %s", qPrintable(name));
    std::fprintf(stderr, "\n");
    return 2;
  }
  auto test = classes.at(QString::fromLocal8Bit(argv[1]))();
  std::vector<char*> qtest_args{argv[0]};
  for (int i = 2; i < argc; ++i) qtest_args.push_back(argv[i]);
  const int status = QTest::qExec(test.get(), static_cast<int>(qtest_args.size()), qtest_args.data());
  test.reset();
  // No leftover top-level widgets: a test that leaks one fails here.
  const QWidgetList leftovers = QApplication::topLevelWidgets();
  if (!leftovers.isEmpty()) {
    std::fprintf(stderr, "FAIL: %lld top-level widgets left after the test:", static_cast<long long>(leftovers.size()));
    for (QWidget* widget : leftovers) std::fprintf(stderr, " %s", widget->metaObject()->className());
    std::fprintf(stderr, "\n");
    return status == 0 ? 1 : status;
  }
  return status;
}
