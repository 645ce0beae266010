/* Shared by the estimate and estimate-samples subcommands: sun flags, option flags, result output.
 */
#ifndef AERIAL_ESTIMATE_COMMON_H
#define AERIAL_ESTIMATE_COMMON_H

#include "aerial/aerial.h"
#include "cli.h"

#define EST_PI 3.14159265358979323846
#define EST_MAX_RUNS 10000

/* Flags of est_parse_model_options, for the commands' flag and value-flag lists. */
#define EST_MODEL_FLAGS                                                                  \
  "--sky-model", "--ground-albedo", "--circumsolar-deg", "--poor-fit-residual-rms", \
      "--poor-fit-inlier-fraction"
#define EST_SUN_SEARCH_FLAGS "--sun-search-deg", "--poor-fit-sun-moved-deg"

/* --sky-model, --ground-albedo, --circumsolar-deg, --poor-fit-residual-rms,
 * --poor-fit-inlier-fraction, --sun-search-deg, --poor-fit-sun-moved-deg into o (absent flags
 * keep o's values). 0 or an exit code. */
int est_parse_model_options(const char* cmd, int argc, char** argv, aerial_estimate_options* o);
/* The usage lines of those flags, with the library's defaults; with_sun_search adds the two
 * --refine-sun ones. Ends with " [--json]\n". */
void est_print_model_usage(int with_sun_search);

/* --samples, --seed, --robust, --refine-sun, --min-elevation-deg, --sun-exclusion-deg and
 * est_parse_model_options' flags into o;
 * --runs into *runs (default 1) and --seed into *seed (default 1). 0 or an exit code. */
int est_parse_options(const char* cmd, int argc, char** argv, aerial_estimate_options* o, int* runs,
                      uint64_t* seed);

/* --sun-zenith-deg Z --sun-azimuth-deg A into *sun; *given = 0 when neither flag is present. */
int est_parse_sun_angles(const char* cmd, int argc, char** argv, aerial_direction* sun, int* given);

#define EST_MAX_WARNINGS 5
#define EST_WARNING_CHARS 320

/* The reasons of a POOR_FIT result as sentences (none when the flag is clear): high residual RMS,
 * few inliers, T at the model's bound, refined sun moved from given_sun. Returns the count. */
int est_warnings(const aerial_estimate_result* r, const aerial_estimate_options* o,
                 aerial_direction given_sun, char warnings[EST_MAX_WARNINGS][EST_WARNING_CHARS]);
/* "warning: TEXT" on stderr per warning, prefix (may be "") before TEXT. */
void est_print_warnings(const char* prefix, char warnings[][EST_WARNING_CHARS], int count);

/* Prints the runs (JSON per docs/cli.md, or a human summary) and their poor-fit warnings (stderr).
 * with_airlight adds airlight_rgb; o and given_sun are what the runs were given. */
void est_print(int json, const aerial_estimate_result* results, int runs, double seconds_total,
               int with_airlight, const aerial_estimate_options* o, aerial_direction given_sun);

const char* est_termination_name(int32_t termination);

#endif
