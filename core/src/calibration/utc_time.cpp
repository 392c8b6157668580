// ISO 8601 UTC timestamps of calibrations (results.hpp).
#include <chrono>
#include <cstdio>
#include <string>

#include "lapsurgie/calibration/results.hpp"

namespace lapsurgie::calibration {

namespace {
using namespace std::chrono;

// Digits at text[at, at + count) as a number, or -1.
int digits_at(std::string_view text, std::size_t at, std::size_t count) {
  if (at + count > text.size()) return -1;
  int value = 0;
  for (std::size_t i = at; i < at + count; ++i) {
    if (text[i] < '0' || text[i] > '9') return -1;
    value = value * 10 + (text[i] - '0');
  }
  return value;
}

Error bad_time(std::string_view text) {
  return Error{"time \"" + std::string(text) +
               "\" is not ISO 8601 UTC like 2026-12-15T03:04:05.678Z"};
}
}  // namespace

std::string format_utc(UnixMillis time) {
  const sys_time<milliseconds> instant{milliseconds{time}};
  const sys_days day = floor<days>(instant);
  const year_month_day date{day};
  const hh_mm_ss<milliseconds> clock{instant - day};
  char text[40];
  std::snprintf(text, sizeof text, "%04d-%02u-%02uT%02d:%02d:%02d.%03dZ", static_cast<int>(date.year()),
                static_cast<unsigned>(date.month()), static_cast<unsigned>(date.day()),
                static_cast<int>(clock.hours().count()), static_cast<int>(clock.minutes().count()),
                static_cast<int>(clock.seconds().count()),
                static_cast<int>(clock.subseconds().count()));
  return text;
}

Expected<UnixMillis> parse_utc(std::string_view text) {
  // "YYYY-MM-DDTHH:MM:SS" then ".mmm" or nothing, then "Z".
  const bool with_fraction = text.size() == 24;
  if ((text.size() != 20 && !with_fraction) || text[4] != '-' || text[7] != '-' || text[10] != 'T' ||
      text[13] != ':' || text[16] != ':' || text.back() != 'Z' || (with_fraction && text[19] != '.')) {
    return bad_time(text);
  }
  const int y = digits_at(text, 0, 4);
  const int mo = digits_at(text, 5, 2);
  const int d = digits_at(text, 8, 2);
  const int h = digits_at(text, 11, 2);
  const int mi = digits_at(text, 14, 2);
  const int s = digits_at(text, 17, 2);
  const int ms = with_fraction ? digits_at(text, 20, 3) : 0;
  if (y < 0 || mo < 0 || d < 0 || h < 0 || mi < 0 || s < 0 || ms < 0) return bad_time(text);
  const year_month_day date{year{y}, month{static_cast<unsigned>(mo)}, day{static_cast<unsigned>(d)}};
  if (!date.ok() || h > 23 || mi > 59 || s > 59) return bad_time(text);
  const auto instant = sys_days{date} + hours{h} + minutes{mi} + seconds{s} + milliseconds{ms};
  return static_cast<UnixMillis>(instant.time_since_epoch().count());
}

}  // namespace lapsurgie::calibration
