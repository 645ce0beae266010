/* The response section of a camera profile (docs/cli.md "Camera profile: response"):
 * {"aerial_camera_profile": 1, "response": {"kind": "table", "inverse": [[r…],[g…],[b…]]}}.
 * "inverse": N samples per channel of the inverse response, entry k the relative linear radiance
 * of normalised code k/(N−1), monotone non-decreasing, 1 at k = N−1. The writer below writes
 * N = 256; the reader takes any N ≥ 2 and resamples it to the 256 8-bit codes. */
#ifndef AERIAL_CLI_RESPONSE_PROFILE_H
#define AERIAL_CLI_RESPONSE_PROFILE_H

#include "aerial_tools/response.h"

/* 0, or CLI_EXIT_USAGE / CLI_EXIT_FAILURE after printing "aerial CMD: ..." (a file that cannot be
 * written or read, a profile without a valid response table). */
int response_profile_write(const char* command, const char* path,
                           const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES]);
int response_profile_read(const char* command, const char* path,
                          double inverse[3][AERIAL_TOOLS_RESPONSE_CODES]);

#endif
