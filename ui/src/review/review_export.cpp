// The review window's exports: CSV of every cycle in the range, PNG of the plots.
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QMessageBox>
#include <QPixmap>

#include "lapsurgie/ui/review/review_window.hpp"

namespace lapsurgie::ui::review {

bool ReviewWindow::exportCsv(const QString& path, QString* error) const {
  const auto [from, to] = range();
  const std::string text = review_csv(recording_, wall_at(from), wall_at(to));
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text) ||
      file.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size())) {
    if (error) *error = tr("%1: not written: %2").arg(path, file.errorString());
    return false;
  }
  return true;
}

bool ReviewWindow::exportPng(const QString& path, QString* error) const {
  const QPixmap image = plots_->grab();
  if (image.isNull() || !image.save(path, "PNG")) {
    if (error) *error = tr("%1: not written (PNG)").arg(path);
    return false;
  }
  return true;
}

void ReviewWindow::choose_csv_file() {
  const auto [from, to] = range();
  const QString suggested = QStringLiteral("review_%1-%2s.csv").arg(from, 0, 'f', 1).arg(to, 0, 'f', 1);
  const QString path = QFileDialog::getSaveFileName(this, tr("Export the range as CSV"), suggested,
                                                    tr("CSV files (*.csv);;All files (*)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportCsv(path, &error)) QMessageBox::warning(this, tr("Not exported"), error);
}

void ReviewWindow::choose_png_file() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export the plots as PNG"), QStringLiteral("review.png"),
                                                    tr("PNG images (*.png);;All files (*)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportPng(path, &error)) QMessageBox::warning(this, tr("Not exported"), error);
}

}  // namespace lapsurgie::ui::review
