// Numeric CSV reading shared by the embedded tables and user sensitivity files.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/common/error.hpp"
#include "core/spectral/sensitivity.hpp"

namespace aerial {
namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// A cell as quoted in a message: at most 64 bytes (a 100 kB field must not become the message).
std::string echo(const std::string& cell) {
  constexpr std::size_t kMax = 64;
  if (cell.size() <= kMax) return cell;
  std::size_t n = kMax;
  while (n > 0 && (static_cast<unsigned char>(cell[n]) & 0xC0) == 0x80) --n;  // whole UTF-8 chars
  return cell.substr(0, n) + "... (" + std::to_string(cell.size()) + " bytes)";
}

}  // namespace

std::vector<std::vector<double>> parse_numeric_csv(const std::string& text,
                                                   const std::string& origin,
                                                   std::size_t expected_columns,
                                                   std::vector<std::string>* header) {
  std::vector<std::vector<double>> columns(expected_columns);
  // A UTF-8 byte-order mark (EF BB BF, as some spreadsheet exports start a file) is skipped: it is
  // not part of the first cell.
  const bool bom = text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
                   static_cast<unsigned char>(text[1]) == 0xBB &&
                   static_cast<unsigned char>(text[2]) == 0xBF;
  std::istringstream is(bom ? text.substr(3) : text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(is, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> cells = split(t);
    if (!have_header) {
      if (cells.size() != expected_columns)
        fail(ErrorKind::Parse, origin, ":", line_no, ": header has ", cells.size(),
             " columns, expected ", expected_columns);
      if (header) *header = cells;
      have_header = true;
      continue;
    }
    if (cells.size() != expected_columns)
      fail(ErrorKind::Parse, origin, ":", line_no, ": ", cells.size(), " values, expected ",
           expected_columns);
    for (std::size_t c = 0; c < expected_columns; ++c) {
      const char* begin = cells[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      // ERANGE with a finite result is an underflow (a subnormal, or a value rounded to 0): a
      // finite number, accepted. Beyond ±DBL_MAX strtod gives ±inf: named as out of range.
      if (cells[c].empty() || end == begin || *end != '\0')
        fail(ErrorKind::Parse, origin, ":", line_no, ": column ", c + 1, " '", echo(cells[c]),
             "' is not a number");
      if (!std::isfinite(v))
        fail(ErrorKind::Parse, origin, ":", line_no, ": column ", c + 1, " '", echo(cells[c]),
             errno == ERANGE ? "' is beyond the range of a double (|x| > 1.8e308)"
                             : "' is not a finite number");
      columns[c].push_back(v);
    }
  }
  if (!have_header) fail(ErrorKind::Parse, origin, ": no header row");
  if (columns[0].empty()) fail(ErrorKind::Parse, origin, ": no data rows after the header");
  return columns;
}

}  // namespace aerial
