#include "lapsurgie/ui/settings_dialog.hpp"

#include <QDialogButtonBox>
#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QRegularExpression>
#include <QSaveFile>
#include <QTabWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <iterator>
#include <map>
#include <utility>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"
#include "settings_fields.hpp"

namespace lapsurgie::ui {
namespace {

using detail::Document;

// Preferences::validate() names QSettings keys; the dialog names its fields.
QString with_field_names(QString message) {
  const std::array<std::pair<QLatin1String, QLatin1String>, 7> names{{
      {QLatin1String("plots/warning_band_deg"), QLatin1String("preferences.warning_band_deg")},
      {QLatin1String("pedals/clutch_key"), QLatin1String("preferences.clutch_key")},
      {QLatin1String("pedals/operator_present_key"), QLatin1String("preferences.operator_present_key")},
      {QLatin1String("pedals/camera_key"), QLatin1String("preferences.camera_key")},
      {QLatin1String("hmd/screen"), QLatin1String("preferences.hmd_screen")},
      {QLatin1String("hmd/sbs_mode"), QLatin1String("preferences.hmd_sbs_mode")},
      {QLatin1String("hmd/hud_disparity_px"), QLatin1String("preferences.hud_disparity_px")},
  }};
  for (const auto& [setting, field] : names) {
    const QString leading = setting + QLatin1String(": ");
    if (message.startsWith(leading)) message.replace(0, leading.size(), QStringLiteral("key '%1': ").arg(field));
    message.replace(setting, field);
  }
  return message;
}

// The dotted key of "SOURCE: key 'a.b.c': RULE".
QString refused_key(const QString& message) {
  static const QRegularExpression pattern(QStringLiteral("key '([^']+)'"));
  return pattern.match(message).captured(1);
}

bool is_under(const QString& key, const QString& refused) {
  return key == refused || key.startsWith(refused + QLatin1Char('.'));
}

QString form_label(const detail::FieldSpec& spec) {
  return spec.unit.isEmpty() ? spec.label : QStringLiteral("%1 (%2)").arg(spec.label, spec.unit);
}

}  // namespace

SettingsDialog::SettingsDialog(std::string config_json, QString source, std::filesystem::path base_dir,
                               Preferences preferences, QWidget* parent)
    : QDialog(parent),
      config_json_(std::move(config_json)),
      source_(std::move(source)),
      base_dir_(std::move(base_dir)),
      config_(teleop::default_config()),
      preferences_(std::move(preferences)) {
  setObjectName(QStringLiteral("settingsDialog"));
  setWindowTitle(tr("Console settings — %1").arg(source_));

  QString load_problem;
  Document document = Document::parse(config_json_, nullptr, false);
  if (!document.is_object()) {
    load_problem = tr("%1: not a JSON object; showing the shipped default instead").arg(source_);
    config_json_ = std::string(teleop::shipped_config_json());
    document = Document::parse(config_json_);
  }

  tabs_ = new QTabWidget(this);
  for (const QString& title : detail::tab_titles()) tabs_->addTab(build_tab(title), title);
  for (const auto& field : fields_) {
    if (field->spec().pointer.empty()) {
      field->show_preference(preferences_);
    } else {
      field->show_value(document);
    }
  }

  auto* note = new QLabel(tr("Loop rate, limits, grasper, DDS, arm and video source settings take effect when the "
                             "console starts again. Scale and orientation mode can also be changed live in Controls; "
                             "the console preferences (head-mounted display included) apply at once."),
                          this);
  note->setObjectName(QStringLiteral("settingsRestartNote"));
  note->setWordWrap(true);

  error_label_ = new QLabel(this);
  error_label_->setObjectName(QStringLiteral("settingsError"));
  error_label_->setWordWrap(true);
  error_label_->setTextFormat(Qt::PlainText);
  error_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  error_label_->setStyleSheet(QStringLiteral("color: #c62828; font-weight: bold;"));
  error_label_->hide();

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &SettingsDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tabs_);
  layout->addWidget(note);
  layout->addWidget(error_label_);
  layout->addWidget(buttons);

  if (!load_problem.isEmpty()) {
    show_refusal(load_problem);
    return;
  }
  // A document the console would refuse is shown as it is, with the reason.
  auto parsed = teleop::parse_config(config_json_, source_.toStdString(), base_dir_);
  if (parsed) {
    config_ = std::move(parsed).value();
  } else {
    show_refusal(QString::fromStdString(parsed.error().message));
  }
}

SettingsDialog::~SettingsDialog() = default;

QWidget* SettingsDialog::build_tab(const QString& title) {
  auto* page = new QWidget(tabs_);
  auto* page_layout = new QVBoxLayout(page);
  auto* plain_form = new QFormLayout();
  page_layout->addLayout(plain_form);
  std::map<QString, QFormLayout*> sections;
  auto form_for = [&](const QString& section) {
    if (section.isEmpty()) return plain_form;
    auto found = sections.find(section);
    if (found != sections.end()) return found->second;
    auto* box = new QGroupBox(section, page);
    page_layout->addWidget(box);
    return sections.emplace(section, new QFormLayout(box)).first->second;
  };

  auto add_fields = [&](const std::vector<detail::FieldSpec>& specs) {
    for (const detail::FieldSpec& spec : specs) {
      if (spec.tab != title) continue;
      auto field = std::make_unique<detail::Field>(spec, page);
      auto* label = new QLabel(form_label(spec), page);
      label->setBuddy(field->widget());
      label->setToolTip(field->widget()->toolTip());
      QFormLayout* form = form_for(spec.section);
      form->addRow(label, field->widget());
      if (!spec.explanation.isEmpty()) {
        auto* explanation = new QLabel(spec.explanation, page);
        explanation->setObjectName(QStringLiteral("explanation.") + spec.key);
        explanation->setWordWrap(true);
        explanation->setTextFormat(Qt::PlainText);
        form->addRow(QString(), explanation);
      }
      fields_.push_back(std::move(field));
    }
  };
  add_fields(detail::config_field_specs());
  add_fields(detail::preference_field_specs());

  const Document document = Document::parse(config_json_, nullptr, false);
  for (const detail::ReadOnlySpec& spec : detail::read_only_specs()) {
    if (spec.tab != title) continue;
    const Document::json_pointer where(spec.pointer);
    const bool present = document.is_object() && document.contains(where);
    auto* value = new QLabel(present ? detail::compact_text(document.at(where)) : tr("(missing)"), page);
    value->setObjectName(QStringLiteral("readOnly.") +
                         QString::fromStdString(spec.pointer.substr(1)).replace(QLatin1Char('/'), QLatin1Char('.')));
    value->setWordWrap(true);
    value->setTextFormat(Qt::PlainText);
    value->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form_for(spec.section)->addRow(spec.label, value);
  }
  if (title == QLatin1String("Console")) {
    auto* where = new QLabel(tr("Console preferences are kept in this computer's settings, not in the "
                                "configuration file."),
                             page);
    where->setWordWrap(true);
    page_layout->addWidget(where);
  }
  page_layout->addStretch(1);
  return page;
}

QWidget* SettingsDialog::field(const QString& dotted_key) const {
  for (const auto& candidate : fields_) {
    if (candidate->spec().key == dotted_key) return candidate->widget();
  }
  return nullptr;
}

void SettingsDialog::accept() {
  clear_refusal();
  Document document = Document::parse(config_json_);
  Preferences edited = preferences_;
  for (const auto& candidate : fields_) {
    const bool is_preference = candidate->spec().pointer.empty();
    if (auto problem = is_preference ? candidate->write_preference(edited) : candidate->write_value(document)) {
      show_refusal(QStringLiteral("%1: %2").arg(is_preference ? tr("Console preferences") : source_, *problem));
      return;
    }
  }
  // The file loader is the judge: the dialog has no rules of its own.
  std::string text = document.dump(2) + "\n";
  auto parsed = teleop::parse_config(text, source_.toStdString(), base_dir_);
  if (!parsed) {
    show_refusal(QString::fromStdString(parsed.error().message));
    return;
  }
  if (auto problem = edited.validate()) {
    show_refusal(tr("Console preferences: %1").arg(with_field_names(*problem)));
    return;
  }
  config_json_ = std::move(text);
  config_ = std::move(parsed).value();
  preferences_ = std::move(edited);
  QDialog::accept();
}

void SettingsDialog::show_refusal(const QString& message) {
  error_text_ = message;
  error_label_->setText(message);
  error_label_->show();
  QString key = refused_key(message);
  auto matches = [this](const QString& refused) {
    std::vector<detail::Field*> found;
    for (const auto& candidate : fields_) {
      if (!refused.isEmpty() && is_under(candidate->spec().key, refused)) found.push_back(candidate.get());
    }
    return found;
  };
  std::vector<detail::Field*> marked = matches(key);
  if (marked.empty() && key.contains(QLatin1Char('.'))) {
    // A read-only key (arms.left.neutral_tip) is decided by its siblings (the
    // arm's port, profile): the edited ones are the suspects.
    marked = matches(key.section(QLatin1Char('.'), 0, -2));
    std::vector<detail::Field*> edited;
    std::copy_if(marked.begin(), marked.end(), std::back_inserter(edited),
                 [](const detail::Field* candidate) { return candidate->is_edited(); });
    if (!edited.empty()) marked = std::move(edited);
  }
  for (detail::Field* candidate : marked) candidate->set_invalid(true);
  if (marked.empty()) return;
  // Focus what the operator changed ("left and right must differ": the one just typed).
  const auto focused = std::find_if(marked.begin(), marked.end(),
                                    [](const detail::Field* candidate) { return candidate->is_edited(); });
  QWidget* first = (focused != marked.end() ? *focused : marked.front())->widget();
  for (int i = 0; i < tabs_->count(); ++i) {
    if (tabs_->widget(i)->isAncestorOf(first)) tabs_->setCurrentIndex(i);
  }
  first->setFocus(Qt::OtherFocusReason);
}

void SettingsDialog::clear_refusal() {
  error_text_.clear();
  error_label_->clear();
  error_label_->hide();
  for (const auto& candidate : fields_) candidate->set_invalid(false);
}

Expected<bool> save_user_configuration(const QString& path, const std::string& config_json) {
  const QFileInfo info(path);
  if (!QDir().mkpath(info.absolutePath())) {
    return Error{QStringLiteral("%1: cannot create the directory %2").arg(path, info.absolutePath()).toStdString()};
  }
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    return Error{QStringLiteral("%1: cannot write: %2").arg(path, file.errorString()).toStdString()};
  }
  const QByteArray bytes = QByteArray::fromStdString(config_json);
  if (file.write(bytes) != bytes.size() || !file.commit()) {
    return Error{QStringLiteral("%1: cannot save: %2").arg(path, file.errorString()).toStdString()};
  }
  return true;
}

}  // namespace lapsurgie::ui
