/* aerial capture: still frames from a camera through libcamera (docs/cli.md). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"

/* The frame path from PATTERN: "%%" is a '%', and one "%d" (or "%0Nd", "%Nd" with N ≤ 32) is the
 * frame number; nothing else of the pattern is a conversion, so a path
 * like "cap_%s.png" is refused instead of being handed to printf as a format.
 * Returns 0, or 1 for a bad pattern, 2 for a path that does not fit in cap bytes. */
static int frame_path(char* out, size_t cap, const char* pattern, int frame) {
  size_t n = 0;
  int numbers = 0;
  const char* p;
  for (p = pattern; *p; ++p) {
    char piece[48];
    size_t len;
    if (*p != '%') {
      piece[0] = *p;
      piece[1] = '\0';
    } else if (p[1] == '%') {
      piece[0] = '%';
      piece[1] = '\0';
      ++p;
    } else {
      int zero = 0, width = 0;
      ++p;
      if (*p == '0') zero = 1, ++p;
      while (*p >= '0' && *p <= '9') {
        width = width * 10 + (*p - '0');
        if (width > 32) return 1;
        ++p;
      }
      if (*p != 'd' || ++numbers > 1) return 1;
      if (zero)
        snprintf(piece, sizeof piece, "%0*d", width, frame);
      else
        snprintf(piece, sizeof piece, "%*d", width, frame);
    }
    len = strlen(piece);
    if (n + len + 1 > cap) return 2;
    memcpy(out + n, piece, len + 1);
    n += len;
  }
  if (n == 0) return 1;
  return 0;
}

static const cli_flag_spec k_capture_flags[] = {
    {"--camera", CLI_INTEGER, "INDEX", "camera index", "0", NULL},
    {"--count", CLI_INTEGER, "N", "frames to capture, 1..100000", "1", NULL},
    {"--timeout-ms", CLI_INTEGER, "T", "wait per frame, milliseconds", "5000", NULL},
    {"-o", CLI_TEXT, "PATTERN", "output path, one %d for the frame number", NULL, NULL},
    CLI_FLAGS_INCLUDE(cli_image_save_flags),
    CLI_FLAGS_INCLUDE(cli_json_flag),
    CLI_FLAGS_END};

static const cli_command k_capture = {
    "capture", "capture -o PATTERN [flags]", k_capture_flags,
    "Still frames through libcamera; PATTERN may hold one %d for the frame number\n"
    "(frame_%03d.png) and %% for a '%'.\n",
    NULL};

int cmd_capture(int argc, char** argv) {
  const char* cmd = "capture";
  const char* pattern;
  int index, count, timeout_ms, rc, k;
  int64_t n = 0;
  char id[256], path[4096];
  aerial_image_save_options save;
  aerial_status s;
  cli_json j = {0, {0}};
  if ((rc = cli_begin(&k_capture, argc, argv)) != CLI_CONTINUE) return rc;
  pattern = cli_flag(argc, argv, "-o");
  index = (int)cli_default_number("--camera");
  count = (int)cli_default_number("--count");
  timeout_ms = (int)cli_default_number("--timeout-ms");
  if ((rc = cli_int(cmd, argc, argv, "--camera", 0, &index))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--count", 0, &count))) return rc;
  if ((rc = cli_int(cmd, argc, argv, "--timeout-ms", 0, &timeout_ms))) return rc;
  if ((rc = cli_parse_image_save(cmd, argc, argv, &save))) return rc;
  if (!pattern) return cli_usage_error(cmd, "-o PATTERN is required");
  switch (frame_path(path, sizeof path, pattern, 0)) {
    case 1:
      return cli_usage_error(cmd,
                             "-o '%s': PATTERN may hold one %%d (or %%03d) for the frame number "
                             "and %%%% for a '%%'; no other %% conversion",
                             pattern);
    case 2:
      return cli_usage_error(cmd, "-o: PATTERN gives a path longer than %d bytes",
                             (int)sizeof path - 1);
    default:
      break;
  }
  if (count < 1 || count > 100000)
    return cli_usage_error(cmd, "--count %d: expected 1..100000", count);
  /* Without capture (no media component, or one built without libcamera) the count fails with a
     status whose message names what is missing. */
  if ((s = aerial_capture_camera_count(&n)) != AERIAL_OK) {
    cli_status_error(cmd, s);
    return CLI_EXIT_FAILURE;
  }
  if (n == 0) {
    fprintf(stderr, "aerial capture: libcamera found no camera on this machine\n");
    return CLI_EXIT_FAILURE;
  }
  if (index < 0 || index >= n)
    return cli_usage_error(cmd, "--camera %d: %lld camera(s) available (0..%lld)", index,
                           (long long)n, (long long)n - 1);
  if ((s = aerial_capture_camera_id(index, id, (int32_t)sizeof id)) != AERIAL_OK)
    return cli_status_error(cmd, s);
  if (cli_has(argc, argv, "--json")) {
    json_begin_object(&j, NULL);
    json_string(&j, "camera", id);
    json_begin_array(&j, "frames");
  }
  for (k = 0; k < count; ++k) {
    aerial_image* frame = NULL;
    aerial_image_view img;
    if (frame_path(path, sizeof path, pattern, k) != 0) { /* a longer frame number */
      fprintf(stderr, "aerial capture: -o: the path for frame %d is too long\n", k);
      return CLI_EXIT_USAGE;
    }
    s = aerial_capture_frame(index, timeout_ms, &frame);
    if (s == AERIAL_OK) s = aerial_image_borrow(frame, &img);
    if (s == AERIAL_OK) s = aerial_image_save(path, &img, &save);
    aerial_image_destroy(frame);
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
