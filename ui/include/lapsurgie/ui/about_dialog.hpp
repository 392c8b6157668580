#pragma once
// Help ▸ About: what exactly is running (core libraries, Fast DDS, GStreamer,
// Qt), selectable so that support can copy it.

#include <QDialog>

namespace lapsurgie::ui {

class AboutDialog : public QDialog {
  Q_OBJECT

 public:
  explicit AboutDialog(QWidget* parent = nullptr);

  /// The version lines the dialog shows, one per component.
  static QString version_report();
};

}  // namespace lapsurgie::ui
