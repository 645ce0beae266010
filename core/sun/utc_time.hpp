// ISO 8601 date-time → seconds since the Unix epoch (UTC).
// Accepted: YYYY-MM-DDTHH:MM[:SS[.fraction]] followed by Z or ±HH:MM / ±HHMM ('t', 'z' and a space
// instead of T are also accepted). A time without a zone designator is rejected: the CLI contract
// says UTC, and guessing the local zone would shift the sun by hours.
#pragma once

#include <string>

namespace aerial {

// Throws Parse with the offending text and position.
double parse_utc_iso8601(const std::string& text);

// Days from 1970-01-01 to a proleptic Gregorian civil date (H. Hinnant's days_from_civil).
long long days_from_civil(long long year, unsigned month, unsigned day);

}  // namespace aerial
