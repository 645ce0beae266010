/* aerial estimate-samples: turbidity from explicit sky samples (sky scanners, spectroradiometers).
 * CSV header zenith_deg,azimuth_deg,luminance (any case); '#' comment lines; all rows are used. */
#define _POSIX_C_SOURCE 199309L
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "commands.h"
#include "estimate_common.h"

static int header_ok(const char* line) {
  const char* want = "zenith_deg,azimuth_deg,luminance";
  size_t i = 0;
  for (; *line && *want; ++line) {
    if (isspace((unsigned char)*line)) continue;
    if (tolower((unsigned char)*line) != *want) return 0;
    ++want, ++i;
  }
  while (*line && isspace((unsigned char)*line)) ++line;
  return *want == '\0' && *line == '\0';
}

/* The samples CSV: a regular file of at most 256 MiB (about 8 million samples); a line, comments
 * included, of at most SAMPLE_LINE_BYTES - 1 bytes. */
#define SAMPLES_FILE_BYTES (256LL << 20)
#define SAMPLE_LINE_BYTES 4096

/* Reads the CSV; returns 0 or an exit code (message printed). */
static int read_samples(const char* cmd, const char* path, aerial_direction** dirs, double** lum,
                        int* count) {
  FILE* f = cli_open_input(cmd, path, SAMPLES_FILE_BYTES);
  char line[SAMPLE_LINE_BYTES];
  int lineno = 0, have_header = 0, cap = 0, got;
  *dirs = NULL, *lum = NULL, *count = 0;
  if (!f) return CLI_EXIT_USAGE;
  while ((got = cli_read_line(f, line, sizeof line)) != 0) {
    char* p = line;
    double z, a, y;
    char* end;
    ++lineno;
    if (got < 0) {
      fclose(f);
      if (got == -2) return cli_usage_error(cmd, "%s:%d: the line holds a NUL byte", path, lineno);
      return cli_usage_error(cmd, "%s:%d: line longer than %d bytes", path, lineno,
                             SAMPLE_LINE_BYTES - 1);
    }
    while (isspace((unsigned char)*p)) ++p;
    if (*p == '\0' || *p == '#') continue;
    if (!have_header) {
      if (!header_ok(p)) {
        fclose(f);
        return cli_usage_error(cmd, "%s:%d: expected the header zenith_deg,azimuth_deg,luminance",
                               path, lineno);
      }
      have_header = 1;
      continue;
    }
    z = strtod(p, &end);
    if (end == p || *end != ',') goto bad;
    p = end + 1;
    a = strtod(p, &end);
    if (end == p || *end != ',') goto bad;
    p = end + 1;
    y = strtod(p, &end);
    if (end == p) goto bad;
    while (isspace((unsigned char)*end)) ++end;
    if (*end != '\0' && *end != '#') goto bad;
    if (!isfinite(z) || !isfinite(a) || !isfinite(y)) goto bad;
    if (*count == cap) {
      aerial_direction* nd;
      double* nl;
      cap = cap ? 2 * cap : 256;
      nd = (aerial_direction*)realloc(*dirs, (size_t)cap * sizeof **dirs);
      if (nd) *dirs = nd;
      nl = (double*)realloc(*lum, (size_t)cap * sizeof **lum);
      if (nl) *lum = nl;
      if (!nd || !nl) {
        fclose(f);
        fprintf(stderr, "aerial %s: out of memory\n", cmd);
        return CLI_EXIT_FAILURE;
      }
    }
    (*dirs)[*count].zenith_rad = z * EST_PI / 180.0;
    (*dirs)[*count].azimuth_rad = a * EST_PI / 180.0;
    (*lum)[*count] = y;
    ++*count;
    continue;
  bad:
    fclose(f);
    return cli_usage_error(
        cmd, "%s:%d: expected three finite numbers zenith_deg,azimuth_deg,luminance", path, lineno);
  }
  fclose(f);
  if (!have_header)
    return cli_usage_error(cmd, "%s: empty (no header zenith_deg,azimuth_deg,luminance)", path);
  return 0;
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static const cli_flag_spec k_estimate_samples_flags[] = {
    {"--sun-zenith-deg", CLI_NUMBER, "Z", "sun zenith angle", NULL, NULL},
    {"--sun-azimuth-deg", CLI_NUMBER, "A", "sun azimuth, clockwise from north", NULL, NULL},
    CLI_FLAGS_INCLUDE(est_run_flags),
    CLI_FLAGS_INCLUDE(est_model_flags),
    CLI_FLAGS_INCLUDE(est_sun_search_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_estimate_samples = {
    "estimate-samples", "estimate-samples FILE.csv --sun-zenith-deg Z --sun-azimuth-deg A [flags]",
    k_estimate_samples_flags,
    "Turbidity from explicit samples: CSV header zenith_deg,azimuth_deg,luminance (relative, any\n"
    "scale); all rows are used except those within C of the sun. Run k uses seed S + k\n"
    "(RANSAC only). Poor fits print 'warning: ...' lines on stderr, as for 'aerial estimate'.\n",
    est_defaults};

int cmd_estimate_samples(int argc, char** argv) {
  const char* cmd = "estimate-samples";
  const char* path;
  aerial_direction* dirs = NULL;
  double* lum = NULL;
  aerial_direction sun;
  aerial_estimate_options o;
  aerial_estimate_result* results = NULL;
  aerial_status s;
  uint64_t seed = 1;
  int rc, runs = 1, count = 0, given = 0, k;
  double t0;
  if ((rc = cli_begin(&k_estimate_samples, argc, argv)) != CLI_CONTINUE) return rc;
  path = cli_positional(argc, argv, &k_estimate_samples);
  if (!path) return cli_usage_error(cmd, "FILE.csv is required");
  aerial_estimate_options_defaults(&o);
  if ((rc = est_parse_options(cmd, argc, argv, 0, &o, &runs, &seed))) return rc;
  if ((rc = est_parse_sun_angles(cmd, argc, argv, &sun, &given))) return rc;
  if (!given) return cli_usage_error(cmd, "--sun-zenith-deg and --sun-azimuth-deg are required");
  if ((rc = read_samples(cmd, path, &dirs, &lum, &count))) goto done;
  results = (aerial_estimate_result*)calloc((size_t)runs, sizeof *results);
  if (!results) {
    rc = CLI_EXIT_FAILURE;
    goto done;
  }
  t0 = now_s();
  for (k = 0; k < runs; ++k) {
    o.seed = seed + (uint64_t)k;
    aerial_estimate_result_defaults(&results[k]);
    s = aerial_turbidity_estimate_samples(dirs, lum, count, sun, &o, &results[k]);
    if (s != AERIAL_OK) {
      rc = cli_status_error(cmd, s);
      goto done;
    }
  }
  est_print(cli_has(argc, argv, "--json"), results, runs, now_s() - t0, 0, &o, sun);
  rc = 0;
done:
  free(results);
  free(dirs);
  free(lum);
  return rc;
}
