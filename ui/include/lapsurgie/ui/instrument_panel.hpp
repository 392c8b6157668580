#pragma once
// The instrument panel: the loaded profile, the tip-target fields and the
// inverse-mapping answer, side by side. It presents what its controller
// computes and reports profile-loading errors; it computes nothing itself.

#include <QPointer>
#include <QString>
#include <QWidget>

class QMessageBox;

namespace lapsurgie::ui {

class InstrumentPanelController;
class InverseResultView;
class ProfileSummaryView;
class TipTargetEditor;

class InstrumentPanel : public QWidget {
  Q_OBJECT

 public:
  explicit InstrumentPanel(InstrumentPanelController& controller, QWidget* parent = nullptr);

  /// Loads a profile file. On failure the old profile stays, the error is
  /// kept in last_error_text() and shown in a message box that does not block
  /// (QMessageBox::open), so scripts and tests can go on.
  bool load_profile_file(const QString& path);
  [[nodiscard]] const QString& last_error_text() const { return last_error_text_; }

 public slots:
  /// Asks for a profile file and loads it.
  void choose_profile_file();

 signals:
  /// A one-line summary for the window's status bar.
  void status_message(const QString& text);

 private:
  void show_profile();
  void show_error(const QString& message);

  InstrumentPanelController& controller_;
  ProfileSummaryView* profile_view_;
  TipTargetEditor* target_editor_;
  InverseResultView* result_view_;
  QPointer<QMessageBox> error_box_;
  QString last_error_text_;
};

}  // namespace lapsurgie::ui
