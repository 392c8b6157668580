#pragma once
// Settings ▸ Configuration: edits a console configuration document in the
// file's own keys and units (resources/config/README.md) and the console's
// Preferences. OK is refused unless the file loader itself
// (teleop::parse_config) and Preferences::validate() accept the result, so
// the dialog can never produce a file the console would refuse to start with.

#include <QDialog>
#include <QString>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/ui/preferences.hpp"

class QLabel;
class QTabWidget;

namespace lapsurgie::ui {

namespace detail {
class Field;
}

class SettingsDialog : public QDialog {
  Q_OBJECT

 public:
  /// `source` names the document in messages (its file name); relative
  /// instrument-profile paths resolve against `base_dir`. A document that is
  /// not a JSON object is replaced by the shipped default, with the reason
  /// shown in the error label.
  SettingsDialog(std::string config_json, QString source, std::filesystem::path base_dir, Preferences preferences,
                 QWidget* parent = nullptr);
  ~SettingsDialog() override;

  /// The edited document (validated once accepted; the given one before).
  [[nodiscard]] const std::string& configJson() const { return config_json_; }
  /// The parsed configuration, SI (the edited one once accepted).
  [[nodiscard]] const teleop::TeleopConfig& config() const { return config_; }
  [[nodiscard]] const Preferences& preferences() const { return preferences_; }
  /// The last refusal, "SOURCE: key 'a.b': rule"; empty when none.
  [[nodiscard]] QString errorText() const { return error_text_; }
  /// The editable widget of a dotted key ("limits.master_staleness_ms",
  /// "arms.left.rcm.x", "preferences.clutch_key"), or nullptr.
  [[nodiscard]] QWidget* field(const QString& dotted_key) const;

 public slots:
  /// Validates; closes only when the file rules and the preferences accept.
  void accept() override;

 private:
  QWidget* build_tab(const QString& title);
  void show_refusal(const QString& message);
  void clear_refusal();

  std::string config_json_;
  QString source_;
  std::filesystem::path base_dir_;
  teleop::TeleopConfig config_;
  Preferences preferences_;
  QString error_text_;
  std::vector<std::unique_ptr<detail::Field>> fields_;
  QTabWidget* tabs_ = nullptr;
  QLabel* error_label_ = nullptr;
};

/// Writes a configuration document to `path` atomically (QSaveFile),
/// creating the directory. A failure names the file and the reason.
Expected<bool> save_user_configuration(const QString& path, const std::string& config_json);

}  // namespace lapsurgie::ui
