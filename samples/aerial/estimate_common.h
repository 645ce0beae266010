/* Shared by the estimate and estimate-samples subcommands: sun flags, option flags, result output.
 */
#ifndef AERIAL_ESTIMATE_COMMON_H
#define AERIAL_ESTIMATE_COMMON_H

#include "aerial/aerial.h"
#include "cli.h"

#define EST_PI 3.14159265358979323846
#define EST_MAX_RUNS 10000

/* --samples, --seed, --robust, --refine-sun, --min-elevation-deg, --sun-exclusion-deg into o;
 * --runs into *runs (default 1) and --seed into *seed (default 1). 0 or an exit code. */
int est_parse_options(const char* cmd, int argc, char** argv, aerial_estimate_options* o, int* runs,
                      uint64_t* seed);

/* --sun-zenith-deg Z --sun-azimuth-deg A into *sun; *given = 0 when neither flag is present. */
int est_parse_sun_angles(const char* cmd, int argc, char** argv, aerial_direction* sun, int* given);

/* Prints the runs (JSON per CLI.md, or a human summary). with_airlight adds airlight_rgb. */
void est_print(int json, const aerial_estimate_result* results, int runs, double seconds_total,
               int with_airlight);

const char* est_termination_name(int32_t termination);

#endif
