#include "core/sun/utc_time.hpp"

#include <cctype>
#include <cmath>

#include "core/common/error.hpp"

namespace aerial {

long long days_from_civil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

namespace {

struct Cursor {
  const std::string& s;
  std::size_t i = 0;
  [[noreturn]] void error(const char* what) const {
    fail(ErrorKind::Parse, "time '", s, "' at position ", i, ": ", what,
         " (expected ISO 8601 UTC like 2013-05-27T15:45:00Z)");
  }
  int digits(int n, const char* what) {
    int v = 0;
    for (int k = 0; k < n; ++k) {
      if (i >= s.size() || !std::isdigit(static_cast<unsigned char>(s[i]))) error(what);
      v = v * 10 + (s[i++] - '0');
    }
    return v;
  }
  void expect(char c, const char* what) {
    if (i >= s.size() || s[i] != c) error(what);
    ++i;
  }
  bool peek(char c) const { return i < s.size() && s[i] == c; }
};

bool leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

}  // namespace

double parse_utc_iso8601(const std::string& text) {
  Cursor c{text};
  const int year = c.digits(4, "year: 4 digits");
  c.expect('-', "'-' after the year");
  const int month = c.digits(2, "month: 2 digits");
  c.expect('-', "'-' after the month");
  const int day = c.digits(2, "day: 2 digits");
  if (month < 1 || month > 12) c.error("month out of 01..12");
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const int mdays = kDays[month - 1] + (month == 2 && leap(year) ? 1 : 0);
  if (day < 1 || day > mdays) c.error("day out of range for the month");
  if (!(c.peek('T') || c.peek('t') || c.peek(' '))) c.error("'T' between date and time");
  ++c.i;
  const int hour = c.digits(2, "hour: 2 digits");
  c.expect(':', "':' after the hour");
  const int minute = c.digits(2, "minute: 2 digits");
  double second = 0;
  if (c.peek(':')) {
    ++c.i;
    second = c.digits(2, "second: 2 digits");
    if (c.peek('.') || c.peek(',')) {
      ++c.i;
      double scale = 0.1;
      if (c.i >= text.size() || !std::isdigit(static_cast<unsigned char>(text[c.i])))
        c.error("digits after the decimal point");
      while (c.i < text.size() && std::isdigit(static_cast<unsigned char>(text[c.i]))) {
        second += scale * (text[c.i++] - '0');
        scale *= 0.1;
      }
    }
  }
  if (hour > 23) c.error("hour out of 00..23");
  if (minute > 59) c.error("minute out of 00..59");
  if (second >= 61) c.error("second out of 00..60");
  int offset_min = 0;
  if (c.peek('Z') || c.peek('z')) {
    ++c.i;
  } else if (c.peek('+') || c.peek('-')) {
    const int sign = text[c.i++] == '-' ? -1 : 1;
    const int oh = c.digits(2, "zone hours: 2 digits");
    if (c.peek(':')) ++c.i;
    const int om = c.digits(2, "zone minutes: 2 digits");
    if (oh > 23 || om > 59) c.error("zone offset out of range");
    offset_min = sign * (oh * 60 + om);
  } else {
    c.error("a zone designator ('Z' or +HH:MM)");
  }
  if (c.i != text.size()) c.error("unexpected trailing characters");
  const long long days = days_from_civil(year, month, day);
  return static_cast<double>(days) * 86400.0 + hour * 3600.0 + minute * 60.0 + second -
         offset_min * 60.0;
}

}  // namespace aerial
