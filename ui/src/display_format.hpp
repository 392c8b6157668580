#pragma once
// How the panels write numbers: in the widget's locale (the same one its spin
// boxes parse), and a dash instead of "nan" when the solver had no value.

#include <QLocale>
#include <QString>
#include <array>
#include <cmath>

namespace lapsurgie::ui::detail {

inline const QString kNoValue = QStringLiteral("—");

inline QString fixed(const QLocale& locale, double value, int decimals) {
  if (!std::isfinite(value)) return kNoValue;
  // A value that rounds to zero reads "0.0", not "-0.0".
  const double step = std::pow(10.0, -decimals);
  if (std::abs(value) < 0.5 * step) value = 0.0;
  return locale.toString(value, 'f', decimals);
}

/// Small residuals (1e-12 mm) need significant digits, not fixed decimals.
inline QString significant(const QLocale& locale, double value, int digits = 3) {
  return std::isfinite(value) ? locale.toString(value, 'g', digits) : kNoValue;
}

template <std::size_t N>
QString fixed_tuple(const QLocale& locale, const std::array<double, N>& values, int decimals) {
  QString text = QStringLiteral("(");
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) text += QStringLiteral(", ");
    text += fixed(locale, values[i], decimals);
  }
  return text + QStringLiteral(")");
}

}  // namespace lapsurgie::ui::detail
