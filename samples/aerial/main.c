/* aerial — command-line tool over the public C ABI (contract: docs/cli.md). */
#include <stdio.h>
#include <string.h>

#include "aerial/aerial.h"
#include "cli.h"
#include "commands.h"

typedef struct command {
  const char* name;
  aerial_command_fn fn;
  const char* summary;
} command;

static const command k_commands[] = {
    {"attenuation", cmd_attenuation, "Γ_c(s) for distances (Eq. 17)"},
    {"lut", cmd_lut, "write an attenuation texture as EXR"},
    {"visibility", cmd_visibility, "turbidity <-> meteorological visibility, weather class"},
    {"cameras", cmd_cameras, "list built-in camera sensitivities"},
    {"demo", cmd_demo, "synthesise a sky, estimate T, build the LUT, haze a scene"},
    {"capture", cmd_capture, "still frames from a camera (libcamera)"},
    {"track", cmd_track, "turbidity over a video, re-estimating only when the sky changes"},
    {"estimate", cmd_estimate, "turbidity of a sky frame (Eq. 9)"},
    {"estimate-samples", cmd_estimate_samples, "turbidity from explicit sky samples (CSV)"},
    {"sun", cmd_sun, "solar position from UTC time and place (NREL SPA)"},
    {"calibrate-geometry", cmd_calibrate_geometry,
     "a fisheye's centre, scale, north and clock offset from suns in frames"},
    {"sky-mask", cmd_sky_mask, "occluder mask of sky frames: trees, buildings, masts, the border"},
    {"calibrate-response", cmd_calibrate_response,
     "a camera's inverse response from an exposure bracket (camera profile)"},
    {"merge-hdr", cmd_merge_hdr, "merge an exposure bracket into a linear EXR"},
    {"sky", cmd_sky, "render a Preetham or Hosek–Wilkie sky into a projection"},
    /* CPU rendering */
    {"apply", cmd_apply, "add haze to an image with a depth map (Eq. 16)"},
    {"remove", cmd_remove, "remove haze from an image with a depth map (inverse Eq. 16)"},
    {"transfer", cmd_transfer, "re-render an image for another turbidity (Eq. 18)"},
    {NULL, NULL, NULL}};

static void print_help(FILE* f) {
  int i;
  fprintf(f, "aerial %s — turbidity-based aerial perspective for outdoor mixed reality\n\n",
          aerial_version_string());
  fprintf(f, "usage: aerial SUBCOMMAND [flags] [--json]\n       aerial SUBCOMMAND --help\n\n");
  for (i = 0; k_commands[i].name; ++i)
    fprintf(f, "  %-18s %s\n", k_commands[i].name, k_commands[i].summary);
  fprintf(f, "\nAngles in degrees (_deg flags), lengths in metres, times as ISO 8601 UTC.\n");
  fprintf(f, "Exit status: 0 ok, 2 bad usage or input, 1 other failure.\n");
}

int main(int argc, char** argv) {
  int i;
  if (argc < 2) { /* a usage error: the help goes to stderr */
    print_help(stderr);
    return CLI_EXIT_USAGE;
  }
  if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
    printf("aerial %s (ABI %u)\n", aerial_version_string(), aerial_abi_version());
    return CLI_EXIT_OK;
  }
  if (strcmp(argv[1], "help") == 0 || strcmp(argv[1], "--help") == 0 ||
      strcmp(argv[1], "-h") == 0) {
    if (argc >= 3) {
      for (i = 0; k_commands[i].name; ++i)
        if (strcmp(argv[2], k_commands[i].name) == 0) {
          char* sub[3];
          sub[0] = argv[2];
          sub[1] = (char*)"--help";
          sub[2] = NULL;
          return k_commands[i].fn(2, sub);
        }
    }
    print_help(stdout);
    return CLI_EXIT_OK;
  }
  for (i = 0; k_commands[i].name; ++i)
    if (strcmp(argv[1], k_commands[i].name) == 0) return k_commands[i].fn(argc - 1, argv + 1);
  fprintf(stderr, "aerial: unknown subcommand '%s' (see 'aerial help')\n", argv[1]);
  return CLI_EXIT_USAGE;
}
