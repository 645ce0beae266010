/* Camera profile response section: writer and a small reader (one file, so that a full profile
 * reader can take its place). */
#include "response_profile.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define MAX_PROFILE_BYTES (16 * 1024 * 1024)
#define MAX_TABLE_SAMPLES 65536

int response_profile_write(const char* command, const char* path,
                           const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES]) {
  char tmp[4096];
  FILE* f;
  int c, k, ok;
  if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
    return cli_usage_error(command, "-o '%s': path too long", path);
  f = fopen(tmp, "w");
  if (!f) return cli_usage_error(command, "-o '%s': cannot write: %s", path, strerror(errno));
  ok = fprintf(f,
               "{\"aerial_camera_profile\": 1, \"response\": {\"kind\": \"table\", "
               "\"inverse\": [") > 0;
  for (c = 0; c < 3; ++c) {
    ok = ok && fprintf(f, "%s\n  [", c ? "," : "") > 0;
    for (k = 0; k < AERIAL_TOOLS_RESPONSE_CODES; ++k)
      ok = ok && fprintf(f, "%s%.9g", k ? ", " : "", inverse[c][k]) > 0;
    ok = ok && fprintf(f, "]") > 0;
  }
  ok = ok && fprintf(f, "]}}\n") > 0;
  ok = (fclose(f) == 0) && ok;
  if (!ok || rename(tmp, path) != 0) {
    remove(tmp);
    return cli_usage_error(command, "-o '%s': write failed: %s", path, strerror(errno));
  }
  return 0;
}

static char* read_text(const char* path, long* size) {
  FILE* f = fopen(path, "rb");
  char* buf;
  long n;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || n > MAX_PROFILE_BYTES ||
      fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    return NULL;
  }
  buf = (char*)malloc((size_t)n + 1);
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  if (buf) buf[n] = '\0';
  *size = n;
  return buf;
}

static const char* skip_space(const char* p) {
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
  return p;
}

/* One channel "[v0, v1, …]" from *p into values (capacity); returns the count or -1. */
static int parse_row(const char** p, double* values, int capacity) {
  const char* s = skip_space(*p);
  int n = 0;
  if (*s != '[') return -1;
  s = skip_space(s + 1);
  while (*s != ']') {
    char* end;
    double v = strtod(s, &end);
    if (end == s || n >= capacity) return -1;
    values[n++] = v;
    s = skip_space(end);
    if (*s == ',')
      s = skip_space(s + 1);
    else if (*s != ']')
      return -1;
  }
  *p = s + 1;
  return n;
}

int response_profile_read(const char* command, const char* path,
                          double inverse[3][AERIAL_TOOLS_RESPONSE_CODES]) {
  long size = 0;
  char* text = read_text(path, &size);
  const char* p;
  double* rows[3] = {NULL, NULL, NULL};
  int counts[3] = {0, 0, 0};
  int c, k, rc = CLI_EXIT_USAGE;
  if (!text) return cli_usage_error(command, "--response '%s': cannot read the file", path);
  if (!strstr(text, "\"aerial_camera_profile\"")) {
    cli_usage_error(command, "--response '%s': not a camera profile (no aerial_camera_profile)",
                    path);
    goto done;
  }
  p = strstr(text, "\"inverse\"");
  if (!p || !strstr(text, "\"table\"")) {
    cli_usage_error(command,
                    "--response '%s': no response table (\"kind\": \"table\" with "
                    "\"inverse\")",
                    path);
    goto done;
  }
  p = skip_space(p + strlen("\"inverse\""));
  if (*p != ':') goto bad;
  p = skip_space(p + 1);
  if (*p != '[') goto bad;
  ++p;
  for (c = 0; c < 3; ++c) {
    rows[c] = (double*)malloc(sizeof(double) * MAX_TABLE_SAMPLES);
    if (!rows[c] || (counts[c] = parse_row(&p, rows[c], MAX_TABLE_SAMPLES)) < 2) goto bad;
    p = skip_space(p);
    if (c < 2) {
      if (*p != ',') goto bad;
      ++p;
    }
  }
  if (*skip_space(p) != ']' || counts[0] != counts[1] || counts[1] != counts[2]) goto bad;
  for (c = 0; c < 3; ++c) {
    const int n = counts[c];
    for (k = 1; k < n; ++k)
      if (!(rows[c][k] >= rows[c][k - 1])) {
        cli_usage_error(command,
                        "--response '%s': inverse[%d][%d] = %g is below the entry before: "
                        "the inverse response must be non-decreasing",
                        path, c, k, rows[c][k]);
        goto done;
      }
    if (!(rows[c][0] >= 0) || !(rows[c][n - 1] > 0) || rows[c][n - 1] > 1e300) goto bad;
    for (k = 0; k < AERIAL_TOOLS_RESPONSE_CODES; ++k) { /* linear in the normalised code */
      const double t = (double)k / (AERIAL_TOOLS_RESPONSE_CODES - 1) * (n - 1);
      const int i = t >= n - 1 ? n - 2 : (int)t;
      inverse[c][k] = (rows[c][i] + (t - i) * (rows[c][i + 1] - rows[c][i])) / rows[c][n - 1];
    }
  }
  rc = 0;
  goto done;
bad:
  cli_usage_error(command,
                  "--response '%s': \"inverse\" must be three equally long arrays of at "
                  "least 2 numbers, non-negative, non-decreasing, ending above 0",
                  path);
done:
  for (c = 0; c < 3; ++c) free(rows[c]);
  free(text);
  return rc;
}
