#pragma once
// Read-only view of one inverse-map answer: status (text and colour), passive
// angles, insertion, residuals, iterations, message and the two poses.

#include <QGroupBox>

class QLabel;

namespace lapsurgie::ui {

struct InverseDisplay;

class InverseResultView : public QGroupBox {
  Q_OBJECT

 public:
  explicit InverseResultView(QWidget* parent = nullptr);

  void show_result(const InverseDisplay& result);

 private:
  QLabel* status_;
  QLabel* theta1_;
  QLabel* theta2_;
  QLabel* insertion_;
  QLabel* position_residual_;
  QLabel* orientation_residual_;
  QLabel* iterations_;
  QLabel* message_;
  QLabel* handle_position_;
  QLabel* handle_quaternion_;
  QLabel* wrist_position_;
  QLabel* wrist_quaternion_;
};

}  // namespace lapsurgie::ui
