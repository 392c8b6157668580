#pragma once
// The questionnaire after each platform (docs/study.md): the paper's five
// TLX-style items on the 1–10 scale, saved to the study database.

#include <QDialog>
#include <array>

#include "lapsurgie/study/study_types.hpp"

class QComboBox;
class QLabel;
class QSpinBox;

namespace lapsurgie::ui::study {

class StudySession;

class QuestionnaireDialog : public QDialog {
  Q_OBJECT

 public:
  explicit QuestionnaireDialog(StudySession& session, QWidget* parent = nullptr);

  /// Preselects a participant and platform (e.g. the one just finished).
  void preset(const QString& participant, lapsurgie::study::Platform platform);
  [[nodiscard]] QString message() const;

 public slots:
  /// Saves; on success the dialog is accepted, otherwise it shows why.
  void save();

 private:
  StudySession& session_;
  QComboBox* participant_;
  QComboBox* platform_;
  std::array<QSpinBox*, 5> scores_{};
  QLabel* message_;
};

}  // namespace lapsurgie::ui::study
