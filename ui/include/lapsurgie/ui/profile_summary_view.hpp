#pragma once
// Read-only view of the loaded instrument profile, in mm and degrees.

#include <QGroupBox>

class QLabel;

namespace lapsurgie::ui {

struct ProfileDisplay;

class ProfileSummaryView : public QGroupBox {
  Q_OBJECT

 public:
  explicit ProfileSummaryView(QWidget* parent = nullptr);

  void show_profile(const ProfileDisplay& profile);

 private:
  QLabel* name_;
  QLabel* note_;
  QLabel* l12_;
  QLabel* l1_;
  QLabel* k_;
  QLabel* theta_max_;
  QLabel* t_offset_;
  QLabel* w_t_;
  QLabel* w_a_;
  QLabel* jaw_max_;
};

}  // namespace lapsurgie::ui
