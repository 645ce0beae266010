/* Shared by the estimate and estimate-samples subcommands: sun flags, option flags, result output.
 */
#ifndef AERIAL_ESTIMATE_COMMON_H
#define AERIAL_ESTIMATE_COMMON_H

#include "aerial/aerial.h"
#include "cli.h"

#define EST_PI 3.14159265358979323846
#define EST_MAX_RUNS 10000

/* Flag groups of the estimators (for CLI_FLAGS_INCLUDE), read by the parsers below:
 * est_model_flags: --sky-model, --ground-albedo, --circumsolar-deg, --poor-fit-residual-rms,
 *   --poor-fit-inlier-fraction (estimate, estimate-samples, track);
 * est_sun_search_flags: --sun-search-deg, --poor-fit-sun-moved-deg (with --refine-sun);
 * est_run_flags: --runs, --seed, --robust, --refine-sun, --refine-sun-azimuth (estimate,
 *   estimate-samples);
 * est_image_flags: --samples, --min-elevation-deg, --sun-exclusion-deg (estimate). */
extern const cli_flag_spec est_model_flags[];
extern const cli_flag_spec est_sun_search_flags[];
extern const cli_flag_spec est_run_flags[];
extern const cli_flag_spec est_image_flags[];
/* The library's defaults (aerial_estimate_options_defaults) of those flags, for cli_command. */
int est_defaults(const char* flag, char* buf, size_t cap);

/* est_model_flags (and est_sun_search_flags when with_sun_search) into o (absent flags keep o's
 * values). 0 or an exit code. */
int est_parse_model_options(const char* cmd, int argc, char** argv, int with_sun_search,
                            aerial_estimate_options* o);

/* est_run_flags, est_sun_search_flags, est_model_flags and (when image) est_image_flags into o;
 * --runs into *runs (default 1) and --seed into *seed (default 1). 0 or an exit code. */
int est_parse_options(const char* cmd, int argc, char** argv, int image, aerial_estimate_options* o,
                      int* runs, uint64_t* seed);

/* --sun-zenith-deg Z --sun-azimuth-deg A into *sun; *given = 0 when neither flag is present. */
int est_parse_sun_angles(const char* cmd, int argc, char** argv, aerial_direction* sun, int* given);

#define EST_MAX_WARNINGS 8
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
