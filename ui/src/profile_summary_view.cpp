#include "lapsurgie/ui/profile_summary_view.hpp"

#include <QFormLayout>
#include <QLabel>

#include "display_format.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"

namespace lapsurgie::ui {
namespace {

QLabel* value_label(const char* object_name, QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setObjectName(QString::fromLatin1(object_name));
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

}  // namespace

ProfileSummaryView::ProfileSummaryView(QWidget* parent)
    : QGroupBox(tr("Instrument profile"), parent),
      name_(value_label("profileName", this)),
      note_(value_label("profileNote", this)),
      l12_(value_label("profileL12", this)),
      l1_(value_label("profileL1", this)),
      k_(value_label("profileK", this)),
      theta_max_(value_label("profileThetaMax", this)),
      t_offset_(value_label("profileTOffset", this)),
      w_t_(value_label("profileWt", this)),
      w_a_(value_label("profileWa", this)),
      jaw_max_(value_label("profileJawMax", this)) {
  setObjectName(QStringLiteral("profileSummary"));
  QFont bold = name_->font();
  bold.setBold(true);
  name_->setFont(bold);
  // The note says whether the numbers were measured; it must not be missed,
  // so it is framed and wraps rather than being cut off.
  note_->setWordWrap(true);
  note_->setFrameShape(QFrame::StyledPanel);
  note_->setMargin(4);
  note_->setStyleSheet(QStringLiteral("QLabel { background: #fff4ce; color: #3d2e00; }"));

  auto* form = new QFormLayout(this);
  form->addRow(tr("Name"), name_);
  form->addRow(tr("Note"), note_);
  form->addRow(tr("l12 (handle 1 → 2)"), l12_);
  form->addRow(tr("l1 (handle 2 → tip)"), l1_);
  form->addRow(tr("k (wrist gearing)"), k_);
  form->addRow(tr("θmax"), theta_max_);
  form->addRow(tr("t_offset (handle 1 → wrist)"), t_offset_);
  form->addRow(tr("w_t"), w_t_);
  form->addRow(tr("w_a"), w_a_);
  form->addRow(tr("Jaw max"), jaw_max_);
}

void ProfileSummaryView::show_profile(const ProfileDisplay& profile) {
  const QLocale loc = locale();
  name_->setText(profile.name);
  note_->setText(profile.note.isEmpty() ? tr("(no note)") : profile.note);
  l12_->setText(detail::fixed(loc, profile.l12_mm, 2) + tr(" mm"));
  l1_->setText(detail::fixed(loc, profile.l1_mm, 2) + tr(" mm"));
  k_->setText(detail::significant(loc, profile.k, 4));
  theta_max_->setText(detail::fixed(loc, profile.theta_max_deg, 2) + tr(" °"));
  t_offset_->setText(detail::fixed_tuple(loc, profile.t_offset_mm, 2) + tr(" mm"));
  w_t_->setText(detail::significant(loc, profile.w_t_per_m, 4) + tr(" /m"));
  w_a_->setText(detail::significant(loc, profile.w_a_per_rad, 4) + tr(" /rad"));
  jaw_max_->setText(detail::fixed(loc, profile.jaw_max_deg, 2) + tr(" °"));
}

}  // namespace lapsurgie::ui
