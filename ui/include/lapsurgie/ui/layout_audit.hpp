#pragma once
// What a person would see wrong in a window, found by walking its visible
// widgets: a widget squeezed below the minimum its layout asked for, a text
// that does not fit (a label or button narrower than its text, an elided
// "…", a panel that scrolls sideways), and a window or dock that is not
// wholly on its screen. The console's tests and its --screenshot audit use
// it (docs/gui.md).

#include <QList>
#include <QString>

class QWidget;

namespace lapsurgie::ui {

struct LayoutFinding {
  QString widget;  ///< "objectName (ClassName)", or the class and its parent's name
  QString rule;    ///< "below its minimum size", "text cut off", "elided", "scrolls sideways", "off screen"
  QString detail;  ///< sizes in px, the text
};

/// Every finding in `window` and its visible descendants (hidden widgets,
/// those in a hidden tab or a closed dock, and Qt's own internals are
/// skipped). Empty when a person would see nothing cut off.
[[nodiscard]] QList<LayoutFinding> audit_layout(const QWidget& window);

/// One line per finding ("widget: rule: detail"), for a test message or a report.
[[nodiscard]] QString describe(const QList<LayoutFinding>& findings);

}  // namespace lapsurgie::ui
