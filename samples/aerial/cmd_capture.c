/* aerial capture: still frames from a camera through libcamera (docs/cli.md). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

int cmd_capture(int argc, char** argv) {
  const char* cmd = "capture";
  static const char* const flags[] = {"--camera", "--count", "--timeout-ms", "-o", "--json",
                                      "--help",   NULL};
  const char* pattern = cli_flag(argc, argv, "-o");
  int index = 0, count = 1, timeout_ms = 5000, rc, k;
  int32_t n = 0;
  char id[256], path[4096];
  aerial_status s;
  cli_json j = {0, {0}};
  if (cli_has(argc, argv, "--help")) {
    printf(
        "usage: aerial capture [--camera INDEX] [--count N] [--timeout-ms T] -o PATTERN [--json]\n"
        "Still frames through libcamera; PATTERN may hold one %%d for the frame number "
        "(frame_%%03d.png).\n");
    return 0;
  }
  if ((rc = cli_check_flags(cmd, argc, argv, flags))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--camera", 0, &index))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--count", 0, &count))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--timeout-ms", 0, &timeout_ms))) return rc;
  if (!pattern) return cli_usage_error(cmd, "-o PATTERN is required");
  if (count < 1 || count > 100000)
    return cli_usage_error(cmd, "--count %d: expected 1..100000", count);
  if (!aerial_capture_available()) {
    fprintf(
        stderr,
        "aerial capture: this aerial was built without libcamera (AERIAL_WITH_LIBCAMERA=OFF)\n");
    return CLI_EXIT_FAILURE;
  }
  if ((s = aerial_capture_camera_count(&n)) != AERIAL_OK) {
    cli_status_error(cmd, s);
    return CLI_EXIT_FAILURE;
  }
  if (n == 0) {
    fprintf(stderr, "aerial capture: libcamera found no camera on this machine\n");
    return CLI_EXIT_FAILURE;
  }
  if (index < 0 || index >= n)
    return cli_usage_error(cmd, "--camera %d: %d camera(s) available (0..%d)", index, n, n - 1);
  if ((s = aerial_capture_camera_id(index, id, (int32_t)sizeof id)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  if (cli_has(argc, argv, "--json")) {
    json_begin_object(&j, NULL);
    json_string(&j, "camera", id);
    json_begin_array(&j, "frames");
  }
  for (k = 0; k < count; ++k) {
    aerial_image_view img;
    if (strstr(pattern, "%"))
      snprintf(path, sizeof path, pattern, k);
    else
      snprintf(path, sizeof path, "%s", pattern);
    s = aerial_capture_frame(index, timeout_ms, &img);
    if (s == AERIAL_OK) {
      s = aerial_image_save(path, &img);
      aerial_image_free(&img);
    }
    if (s != AERIAL_OK) {
      cli_status_error(cmd, s);
      return CLI_EXIT_FAILURE;
    }
    if (cli_has(argc, argv, "--json"))
      json_string(&j, NULL, path);
    else
      printf("%s: frame %d from %s\n", path, k, id);
  }
  if (cli_has(argc, argv, "--json")) {
    json_end_array(&j);
    json_end_object(&j);
    json_finish(&j);
  }
  return 0;
}
