#include "lapsurgie/ui/layout_audit.hpp"

#include <QAbstractButton>
#include <QDockWidget>
#include <QLabel>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QStringList>
#include <QTextDocument>
#include <QWidget>
#include <QWidgetItem>

namespace lapsurgie::ui {
namespace {

QString name_of(const QWidget& widget) {
  const QString type = QString::fromLatin1(widget.metaObject()->className());
  if (!widget.objectName().isEmpty()) return QStringLiteral("%1 (%2)").arg(widget.objectName(), type);
  const QWidget* parent = widget.parentWidget();
  while (parent && parent->objectName().isEmpty()) parent = parent->parentWidget();
  const QString text = [&widget] {
    if (const auto* label = qobject_cast<const QLabel*>(&widget)) return label->text().left(40);
    if (const auto* button = qobject_cast<const QAbstractButton*>(&widget)) return button->text();
    return QString();
  }();
  return QStringLiteral("%1%2 in %3")
      .arg(type, text.isEmpty() ? QString() : QStringLiteral(" '%1'").arg(text),
           parent ? parent->objectName() : QStringLiteral("the window"));
}

QString size_text(const QSize& size) { return QStringLiteral("%1×%2").arg(size.width()).arg(size.height()); }

// Qt's own parts (scroll bars, viewports, tab-bar scrollers) are sized by
// their owners, which the walk checks instead.
bool qt_internal(const QWidget& widget) {
  return widget.objectName().startsWith(QStringLiteral("qt_")) || qobject_cast<const QScrollBar*>(&widget) ||
         (widget.parentWidget() && widget.parentWidget()->objectName().startsWith(QStringLiteral("qt_")) &&
          qobject_cast<const QAbstractButton*>(&widget) == nullptr && qobject_cast<const QLabel*>(&widget) == nullptr);
}

QString plain_text(const QLabel& label) {
  if (label.textFormat() == Qt::PlainText || !Qt::mightBeRichText(label.text())) return label.text();
  QTextDocument document;
  document.setHtml(label.text());
  return document.toPlainText();
}

void check_minimum(const QWidget& widget, QList<LayoutFinding>& findings) {
  // What the layout would grant at least: the minimum size, or the hint
  // where the size policy asks for it (QWidgetItem applies those rules).
  const QSize minimum = QWidgetItem(const_cast<QWidget*>(&widget)).minimumSize();
  const QSize size = widget.size();
  if (size.width() < minimum.width() || size.height() < minimum.height()) {
    findings.append({name_of(widget), QStringLiteral("below its minimum size"),
                     QStringLiteral("%1, needs %2").arg(size_text(size), size_text(minimum))});
  }
}

void check_label(const QLabel& label, QList<LayoutFinding>& findings) {
  const QString text = plain_text(label);
  if (text.trimmed().isEmpty() || !label.pixmap().isNull()) return;
  if (text.contains(QChar(0x2026)) && !label.property("ellipsisIsContent").toBool()) {
    findings.append({name_of(label), QStringLiteral("elided"), text.left(80)});
  }
  const QRect room = label.contentsRect();
  if (label.wordWrap()) {
    const int needed = label.heightForWidth(label.width());
    if (needed > label.height() + 1) {
      findings.append({name_of(label), QStringLiteral("text cut off"),
                       QStringLiteral("needs %1 px of height, has %2: '%3'").arg(needed).arg(label.height()).arg(text.left(80))});
    }
    return;
  }
  const int needed = label.sizeHint().width();
  if (needed > label.width() + 1 || label.sizeHint().height() > label.height() + 1) {
    findings.append({name_of(label), QStringLiteral("text cut off"),
                     QStringLiteral("needs %1, has %2 (text area %3): '%4'")
                         .arg(size_text(label.sizeHint()), size_text(label.size()), size_text(room.size()), text.left(80))});
  }
}

void check_button(const QAbstractButton& button, QList<LayoutFinding>& findings) {
  if (button.text().isEmpty()) return;
  const QSize needed = button.minimumSizeHint();
  if (needed.width() > button.width() || needed.height() > button.height()) {
    findings.append({name_of(button), QStringLiteral("text cut off"),
                     QStringLiteral("needs %1, has %2: '%3'").arg(size_text(needed), size_text(button.size()), button.text())});
  }
}

void check_scroll_area(const QScrollArea& area, QList<LayoutFinding>& findings) {
  if (area.horizontalScrollBar()->isVisible()) {
    const QWidget* content = area.widget();
    findings.append({name_of(area), QStringLiteral("scrolls sideways"),
                     QStringLiteral("content %1 wide in a %2 px view")
                         .arg(content ? content->width() : 0)
                         .arg(area.viewport()->width())});
  }
}

void check_on_screen(const QWidget& widget, const QRect& screen, QList<LayoutFinding>& findings) {
  const QRect global(widget.mapToGlobal(QPoint(0, 0)), widget.size());
  if (!screen.contains(global)) {
    findings.append({name_of(widget), QStringLiteral("off screen"),
                     QStringLiteral("at %1,%2 %3 on a screen %4,%5 %6")
                         .arg(global.x()).arg(global.y()).arg(size_text(global.size()))
                         .arg(screen.x()).arg(screen.y()).arg(size_text(screen.size()))});
  }
}

}  // namespace

QList<LayoutFinding> audit_layout(const QWidget& window) {
  QList<LayoutFinding> findings;
  const QScreen* screen = window.screen();
  const QRect available = screen ? screen->availableGeometry() : QRect();
  if (screen) check_on_screen(window, available, findings);
  for (const QWidget* widget : window.findChildren<QWidget*>()) {
    // Hidden, behind another tab, or Qt's own: not what a person sees.
    if (!widget->isVisible() || widget->isWindow() || widget->visibleRegion().isEmpty() || qt_internal(*widget) ||
        widget->inherits("QHeaderView")) {
      continue;
    }
    check_minimum(*widget, findings);
    if (const auto* label = qobject_cast<const QLabel*>(widget)) check_label(*label, findings);
    if (const auto* button = qobject_cast<const QAbstractButton*>(widget)) check_button(*button, findings);
    if (const auto* area = qobject_cast<const QScrollArea*>(widget)) check_scroll_area(*area, findings);
    if (qobject_cast<const QDockWidget*>(widget) && screen) check_on_screen(*widget, available, findings);
  }
  return findings;
}

QString describe(const QList<LayoutFinding>& findings) {
  QStringList lines;
  for (const LayoutFinding& finding : findings) {
    lines << QStringLiteral("%1: %2: %3").arg(finding.widget, finding.rule, finding.detail);
  }
  return lines.join(QLatin1Char('\n'));
}

}  // namespace lapsurgie::ui
