#pragma once
// The settings dialog's fields: one editable widget per key of the console
// configuration file, in the file's own units, so that the file loader's rules
// (teleop::parse_config) are the dialog's rules; plus the console Preferences.
// A field leaves its key untouched unless the operator changed it, so a
// document round-trips digit for digit.

#include <QString>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/ui/preferences.hpp"

class QComboBox;
class QScreen;
class QWidget;

namespace lapsurgie::ui::detail {

/// Keeps the document's key order (the file is edited by people too).
using Document = nlohmann::ordered_json;

enum class FieldKind {
  number,   ///< QLineEdit: any text, so the file's rule (not a widget range) refuses
  integer,  ///< QSpinBox with a range far wider than the rule
  boolean,  ///< QCheckBox
  text,     ///< QLineEdit
  key,      ///< QKeySequenceEdit (preferences only)
  choice,   ///< QComboBox of FieldSpec::choices; the value is the word, a JSON string
  screen,   ///< QComboBox of the connected screens by QScreen::name() (preferences only)
};

/// One entry of a choice: the word written (file or QSettings) and what the operator reads.
struct Choice {
  QString word;
  QString label;
};

struct FieldSpec {
  QString key;          ///< dotted key, also the widget's objectName
  QString tab;          ///< tab title
  QString section;      ///< group box inside the tab, or empty
  QString label;        ///< what the operator reads
  QString unit;         ///< the file's unit, or empty
  QString rule;         ///< the rule, as resources/config/README.md states it
  FieldKind kind;
  std::string pointer;  ///< JSON pointer into the document; empty for preferences
  QString fallback;     ///< shown when an optional key is absent (dds.*, video.*)
  std::vector<Choice> choices;  ///< FieldKind::choice only
  QString explanation;          ///< a line shown under the field, or empty
};

/// Values shown but not edited here (calibration results): passed through.
struct ReadOnlySpec {
  QString tab;
  QString section;
  QString label;
  std::string pointer;
};

const std::vector<FieldSpec>& config_field_specs();
const std::vector<FieldSpec>& preference_field_specs();
const std::vector<ReadOnlySpec>& read_only_specs();
/// Tab titles in display order.
const std::vector<QString>& tab_titles();

/// One field's widget and the text it showed when the document was loaded.
class Field {
 public:
  Field(FieldSpec spec, QWidget* parent);

  [[nodiscard]] const FieldSpec& spec() const { return spec_; }
  [[nodiscard]] QWidget* widget() const { return widget_; }

  /// Shows the document's value (or the fallback when the key is absent).
  void show_value(const Document& document);
  void show_preference(const Preferences& preferences);

  /// Writes the edited value into `document` when it differs from what was
  /// shown; a problem is "key '<dotted>': <why>".
  [[nodiscard]] std::optional<QString> write_value(Document& document) const;
  [[nodiscard]] std::optional<QString> write_preference(Preferences& preferences) const;

  /// Whether the operator changed the value since it was shown.
  [[nodiscard]] bool is_edited() const { return current_text() != shown_text_; }

  /// Red frame and property "invalid" (for tests and style sheets).
  void set_invalid(bool invalid);

 private:
  [[nodiscard]] QString current_text() const;
  void set_text(const QString& text);
  [[nodiscard]] std::optional<double> parsed_number() const;

  FieldSpec spec_;
  QWidget* widget_;
  QString shown_text_;
};

/// The screen combo's entries: "Primary screen (NAME — W×H)" (the word ""),
/// each connected screen with a name as "NAME — W×H" (physical pixels; the
/// word is its name; a screen without a name cannot be saved and is only
/// described when primary), and `selected` marked "(not connected)" when no
/// screen has that name.
/// `selected` is current afterwards. `leaving` (a screen being removed) is
/// left out.
void fill_screen_choices(QComboBox& combo, const QString& selected, const QScreen* leaving = nullptr);

/// A JSON value in one line, for the read-only rows.
QString compact_text(const Document& value);

}  // namespace lapsurgie::ui::detail
