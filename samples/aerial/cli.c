/* open, fstat, fcntl, fdopen */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char* match_flag(const char* arg, const char* name) {
  size_t n = strlen(name);
  if (strncmp(arg, name, n) != 0) return NULL;
  if (arg[n] == '\0') return arg + n;
  if (arg[n] == '=') return arg + n + 1;
  return NULL;
}

/* A negative number or list as a value ("-5", "-1,1,1", "-.5e3"): '-' then a digit or '.'. */
static int is_negative_value(const char* a) {
  return a[0] == '-' &&
         (isdigit((unsigned char)a[1]) || (a[1] == '.' && isdigit((unsigned char)a[2])));
}

/* An argument that is a flag, not a value ("--model --turbidity 3": --model has no value). */
static int is_flag(const char* a) { return a[0] == '-' && a[1] != '\0' && !is_negative_value(a); }

/* ---- Flag tables ---- */
static const cli_command* g_current;

const cli_command* cli_current(void) { return g_current; }

static const cli_flag_spec* find_in(const cli_flag_spec* t, const char* name) {
  for (; t && t->name; ++t) {
    if (t->kind == CLI_INCLUDE) {
      const cli_flag_spec* f = find_in(t->group, name);
      if (f) return f;
    } else if (strcmp(t->name, name) == 0) {
      return t;
    }
  }
  return NULL;
}

const cli_flag_spec* cli_find_flag(const cli_command* spec, const char* name) {
  return spec ? find_in(spec->flags, name) : NULL;
}

static const char* kind_name(cli_kind k) {
  switch (k) {
    case CLI_SWITCH:
      return "a switch";
    case CLI_NUMBER:
      return "a number";
    case CLI_INTEGER:
      return "an integer";
    case CLI_TEXT:
      return "a text value";
    default:
      return "a group";
  }
}

/* The table entry of a flag the running command reads; a flag outside the table, or read as the
 * wrong kind, is a bug of the command (its table and its parsing disagree): abort. */
static const cli_flag_spec* declared(const char* name, const char* how, int want_value,
                                     int want_number, int want_integer) {
  const cli_flag_spec* f = cli_find_flag(g_current, name);
  const char* why = NULL;
  if (!f)
    why = "is not in the command's flag table";
  else if (want_value && f->kind == CLI_SWITCH)
    why = "is a switch in the flag table but is read as taking a value";
  else if (want_number && f->kind != CLI_NUMBER && f->kind != CLI_INTEGER)
    why = "is not a number in the flag table";
  else if (want_integer && f->kind != CLI_INTEGER)
    why = "is not an integer in the flag table";
  if (why) {
    fprintf(stderr, "aerial %s: internal error: %s(\"%s\"): %s %s%s%s\n",
            g_current ? g_current->name : "(no command)", how, name, name, why,
            f ? ", declared as " : "", f ? kind_name(f->kind) : "");
    abort();
  }
  return f;
}

static void help_name(const cli_flag_spec* f, char* buf, size_t cap) {
  if (f->kind == CLI_SWITCH || !f->metavar)
    snprintf(buf, cap, "%s", f->name);
  else
    snprintf(buf, cap, "%s %s", f->name, f->metavar);
}

static int table_width(const cli_flag_spec* t, int w) {
  char buf[160];
  for (; t && t->name; ++t) {
    if (t->kind == CLI_INCLUDE) {
      w = table_width(t->group, w);
      continue;
    }
    help_name(t, buf, sizeof buf);
    if ((int)strlen(buf) > w) w = (int)strlen(buf);
  }
  return w;
}

/* Defaults of the shared groups, from the library. */
static int common_default(const char* flag, char* buf, size_t cap) {
  aerial_atmosphere atm;
  aerial_atmosphere_defaults(&atm);
  if (strcmp(flag, "--height-m") == 0) return snprintf(buf, cap, "%g", atm.observer_height_m) > 0;
  if (strcmp(flag, "--model") == 0)
    return snprintf(buf, cap, "%s", aerial_scattering_model_name(atm.scattering_model)) > 0;
  return 0;
}

static void print_table(const cli_command* spec, const cli_flag_spec* t, int w, FILE* out) {
  char name[160], def[64];
  for (; t && t->name; ++t) {
    const char* d = t->def;
    if (t->kind == CLI_INCLUDE) {
      print_table(spec, t->group, w, out);
      continue;
    }
    help_name(t, name, sizeof name);
    if ((spec->defaults && spec->defaults(t->name, def, sizeof def)) ||
        common_default(t->name, def, sizeof def))
      d = def;
    if ((int)strlen(name) > w) /* a long name: its help on the next line */
      fprintf(out, "  %s\n  %-*s  %s", name, w, "", t->help ? t->help : "");
    else
      fprintf(out, "  %-*s  %s", w, name, t->help ? t->help : "");
    if (d) fprintf(out, " (default %s)", d);
    fputc('\n', out);
  }
}

/* Every flag the synopsis names must be in the table (the synopsis is hand-written). */
static void check_usage(const cli_command* spec) {
  const char* p = spec->usage;
  while (p && (p = strchr(p, '-')) != NULL) {
    char flag[64];
    size_t n = 0;
    const int starts = p == spec->usage || !(isalnum((unsigned char)p[-1]) || p[-1] == '-');
    const int is_o = p[1] == 'o' && !isalnum((unsigned char)p[2]) && p[2] != '-';
    if (!starts || !(p[1] == '-' || is_o)) {
      ++p;
      continue;
    }
    while (p[n] && (isalnum((unsigned char)p[n]) || p[n] == '-') && n + 1 < sizeof flag) {
      flag[n] = p[n];
      ++n;
    }
    flag[n] = '\0';
    if (strcmp(flag, "--help") != 0 && n > 1 && !cli_find_flag(spec, flag)) {
      fprintf(stderr, "aerial %s: internal error: the usage line names %s, not in the flag table\n",
              spec->name, flag);
      abort();
    }
    p += n;
  }
}

void cli_print_help(const cli_command* spec, FILE* out) {
  int w = table_width(spec->flags, (int)strlen("--help"));
  check_usage(spec);
  if (w > 28) w = 28;
  fprintf(out, "usage: aerial %s\n\nflags:\n", spec->usage);
  print_table(spec, spec->flags, w, out);
  fprintf(out, "  %-*s  %s\n", w, "--help", "print this help");
  if (spec->notes) fprintf(out, "\n%s", spec->notes);
}

double cli_default_number(const char* name) {
  const cli_flag_spec* f = declared(name, "cli_default_number", 1, 1, 0);
  char* end;
  double d = f->def ? strtod(f->def, &end) : 0.0;
  if (!f->def || *end != '\0') {
    fprintf(stderr, "aerial %s: internal error: %s has no numeric default in the flag table\n",
            g_current->name, name);
    abort();
  }
  return d;
}

int cli_begin(const cli_command* spec, int argc, char** argv) {
  int i;
  g_current = spec;
  for (i = 1; i < argc; ++i)
    if (strlen(argv[i]) > CLI_MAX_ARG_BYTES)
      return cli_usage_error(spec->name, "argument %d ('%s') is longer than %d bytes", i,
                             cli_excerpt(argv[i]), CLI_MAX_ARG_BYTES);
  for (i = 1; i < argc; ++i)
    if (match_flag(argv[i], "--help")) {
      cli_print_help(spec, stdout);
      return CLI_EXIT_OK;
    }
  if (cli_check_flags(spec, argc, argv)) return CLI_EXIT_USAGE;
  return CLI_CONTINUE;
}

const char* cli_flag(int argc, char** argv, const char* name) {
  int i;
  declared(name, "cli_flag", 1, 0, 0);
  for (i = 1; i < argc; ++i) {
    const char* rest = match_flag(argv[i], name);
    if (!rest) continue;
    if (*rest) return rest;
    if (argv[i][strlen(name)] == '=') return NULL; /* "--name=": an empty value */
    if (i + 1 < argc && !is_flag(argv[i + 1])) return argv[i + 1];
    return NULL;
  }
  return NULL;
}

int cli_has(int argc, char** argv, const char* name) {
  int i;
  declared(name, "cli_has", 0, 0, 0);
  for (i = 1; i < argc; ++i)
    if (match_flag(argv[i], name)) return 1;
  return 0;
}

static int takes_value(const char* arg, const cli_command* spec) {
  const cli_flag_spec* f;
  if (!spec || strchr(arg, '=')) return 0;
  f = cli_find_flag(spec, arg);
  return f && f->kind != CLI_SWITCH;
}

const char* cli_positional(int argc, char** argv, const cli_command* spec) {
  int i;
  for (i = 1; i < argc; ++i) {
    if (argv[i][0] == '-' && argv[i][1] != '\0') {
      if (takes_value(argv[i], spec)) ++i;
      continue;
    }
    return argv[i];
  }
  return NULL;
}

int cli_positionals(int argc, char** argv, const cli_command* spec, const char** out, int cap) {
  int i, n = 0;
  for (i = 1; i < argc; ++i) {
    if (argv[i][0] == '-' && argv[i][1] != '\0') {
      if (takes_value(argv[i], spec)) ++i;
      continue;
    }
    if (n < cap) out[n] = argv[i];
    ++n;
  }
  return n;
}

/* The flag of the table that arg names ("--name" or "--name=value"), or NULL; "--help" is in
 * every table. */
static const char* known_flag(const cli_command* spec, const char* a, char* buf, size_t cap) {
  size_t n = strcspn(a, "=");
  const cli_flag_spec* f;
  if (n >= cap) return NULL;
  memcpy(buf, a, n);
  buf[n] = '\0';
  if (strcmp(buf, "--help") == 0) return buf;
  f = cli_find_flag(spec, buf);
  return f ? f->name : NULL;
}

int cli_check_flags(const cli_command* spec, int argc, char** argv) {
  int i;
  for (i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* known;
    char buf[128];
    if (a[0] != '-' || a[1] == '\0') continue;
    if (is_negative_value(a)) continue; /* "-5", "-1,1,1": a value, not a flag */
    if (a[1] != '-' && strcmp(a, "-o") != 0) {
      char* end;
      strtod(a, &end);
      if (*end == '\0') continue;
    }
    known = known_flag(spec, a, buf, sizeof buf);
    if (!known)
      return cli_usage_error(spec->name, "unknown flag '%s' (see 'aerial %s --help')",
                             cli_excerpt(a), spec->name);
    {
      /* a repeated flag would silently keep its first value */
      const size_t n = strlen(known);
      int j;
      for (j = 1; j < i; ++j)
        if (strncmp(argv[j], known, n) == 0 && (argv[j][n] == '\0' || argv[j][n] == '='))
          return cli_usage_error(spec->name, "flag '%s' given more than once", known);
    }
  }
  return 0;
}

const char* cli_excerpt(const char* s) {
  static char buffers[4][CLI_EXCERPT_BYTES + 32];
  static int next = 0;
  size_t n = strlen(s), head = CLI_EXCERPT_BYTES;
  char* out;
  if (n <= CLI_EXCERPT_BYTES) return s;
  while (head > 0 && ((unsigned char)s[head] & 0xC0) == 0x80) --head; /* a UTF-8 boundary */
  out = buffers[next];
  next = (next + 1) % 4;
  snprintf(out, sizeof buffers[0], "%.*s\xE2\x80\xA6 (%zu bytes)", (int)head, s, n);
  return out;
}

FILE* cli_open_input(const char* command, const char* path, long long cap_bytes) {
  struct stat st;
  FILE* f;
  /* O_NONBLOCK: a FIFO without a writer cannot block the open (it is refused below) */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    fprintf(stderr, "aerial %s: %s: cannot open for reading (%s)\n", command, path,
            strerror(errno));
    return NULL;
  }
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    fprintf(stderr, "aerial %s: %s: not a regular file (%s)\n", command, path,
            S_ISDIR(st.st_mode)    ? "a directory"
            : S_ISCHR(st.st_mode)  ? "a character device"
            : S_ISFIFO(st.st_mode) ? "a FIFO"
                                   : "not a plain file");
    close(fd);
    return NULL;
  }
  if ((long long)st.st_size > cap_bytes) {
    fprintf(stderr, "aerial %s: %s: %lld bytes, more than the limit of %lld for this file\n",
            command, path, (long long)st.st_size, cap_bytes);
    close(fd);
    return NULL;
  }
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  f = fdopen(fd, "r");
  if (!f) {
    fprintf(stderr, "aerial %s: %s: cannot open for reading\n", command, path);
    close(fd);
  }
  return f;
}

int cli_read_line(FILE* f, char* line, size_t capacity) {
  size_t n = 0;
  int c;
  while ((c = getc(f)) != EOF && c != '\n') {
    if (n + 1 >= capacity) return -1; /* longer than the buffer: an error, not two lines */
    if (c == '\0') return -2;         /* text after it would be silently ignored */
    line[n++] = (char)c;
  }
  if (c == EOF && n == 0) return 0;
  if (n > 0 && line[n - 1] == '\r') --n;
  line[n] = '\0';
  return 1;
}

int cli_usage_error(const char* command, const char* fmt, ...) {
  va_list ap;
  fprintf(stderr, "aerial %s: ", command);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  return CLI_EXIT_USAGE;
}

static aerial_status borrow_or_destroy(aerial_status s, aerial_image** image,
                                       aerial_image_view* view) {
  if (s == AERIAL_OK) s = aerial_image_borrow(*image, view);
  if (s != AERIAL_OK) {
    aerial_image_destroy(*image);
    *image = NULL;
  }
  return s;
}

aerial_status cli_image_load(const aerial_context* context, const char* path, aerial_image** image,
                             aerial_image_view* view) {
  memset(view, 0, sizeof *view);
  return borrow_or_destroy(aerial_image_load(context, path, image), image, view);
}

aerial_status cli_image_create(int32_t width, int32_t height, int32_t format, int32_t transfer,
                               aerial_image** image, aerial_image_view* view) {
  memset(view, 0, sizeof *view);
  return borrow_or_destroy(aerial_image_create(width, height, format, transfer, image), image,
                           view);
}

int cli_status_error(const char* command, aerial_status status) {
  const char* name = aerial_status_name(status);
  fprintf(stderr, "aerial %s: %s: %s\n", command, name ? name : "unknown status",
          aerial_last_error());
  switch (status) {
    case AERIAL_ERROR_INVALID_ARGUMENT:
    case AERIAL_ERROR_OUT_OF_DOMAIN:
    case AERIAL_ERROR_BUFFER_TOO_SMALL:
    case AERIAL_ERROR_IO:
    case AERIAL_ERROR_PARSE:
    case AERIAL_ERROR_NOT_FOUND:
    case AERIAL_ERROR_NO_DATA:
    case AERIAL_ERROR_UNSUPPORTED: /* an unknown extension, a directory, a pixel layout */
      return CLI_EXIT_USAGE;
    default:
      return CLI_EXIT_FAILURE;
  }
}

int cli_double(const char* command, int argc, char** argv, const char* name, int required,
               double* out) {
  const char* v;
  char* end;
  double d;
  declared(name, "cli_double", 1, 1, 0);
  v = cli_flag(argc, argv, name);
  if (!v) {
    if (cli_has(argc, argv, name)) return cli_usage_error(command, "%s needs a value", name);
    if (required) return cli_usage_error(command, "%s is required", name);
    return 0;
  }
  d = strtod(v, &end);
  if (end == v || *end != '\0' || !isfinite(d))
    return cli_usage_error(command, "%s '%s': expected a finite number", name, cli_excerpt(v));
  *out = d;
  return 0;
}

int cli_int(const char* command, int argc, char** argv, const char* name, int required, int* out) {
  double d = 0;
  int rc;
  declared(name, "cli_int", 1, 1, 1);
  rc = cli_double(command, argc, argv, name, required, &d);
  if (rc) return rc;
  if (!cli_flag(argc, argv, name)) return 0;
  if (d != floor(d) || d < -2147483648.0 || d > 2147483647.0)
    return cli_usage_error(command, "%s '%s': expected an integer in [-2147483648, 2147483647]",
                           name, cli_excerpt(cli_flag(argc, argv, name)));
  *out = (int)d;
  return 0;
}

int cli_double_list(const char* command, const char* flag, const char* text, double* out,
                    int capacity, int* count) {
  const char* p = text;
  int n = 0;
  while (*p) {
    char* end;
    double d = strtod(p, &end);
    if (end == p || !isfinite(d))
      return cli_usage_error(command, "%s '%s': expected comma-separated finite numbers", flag,
                             cli_excerpt(text));
    if (n >= capacity) return cli_usage_error(command, "%s: more than %d values", flag, capacity);
    out[n++] = d;
    p = end;
    if (*p == ',')
      ++p;
    else if (*p != '\0')
      return cli_usage_error(command, "%s '%s': expected comma-separated finite numbers", flag,
                             cli_excerpt(text));
  }
  if (n == 0) return cli_usage_error(command, "%s: no values", flag);
  *count = n;
  return 0;
}

const cli_flag_spec cli_atmosphere_flags[] = {
    {"--height-m", CLI_NUMBER, "H", "observer height above sea level, metres", NULL, NULL},
    {"--model", CLI_TEXT, "M", "scattering coefficients: morales2014, zhao, preetham1999", NULL,
     NULL},
    CLI_FLAGS_END};
const cli_flag_spec cli_camera_flags[] = {
    {"--camera", CLI_TEXT, "NAME|FILE",
     "built-in camera sensitivity (see 'aerial cameras') or a camera profile .json", NULL, NULL},
    {"--camera-csv", CLI_TEXT, "FILE", "camera sensitivity CSV wavelength_nm,r,g,b", NULL, NULL},
    CLI_FLAGS_END};
const cli_flag_spec cli_camera_profile_flags[] = {
    {"--camera", CLI_TEXT, "FILE|NAME",
     "camera profile .json (response, vignetting, geometry) or a built-in camera name", NULL, NULL},
    CLI_FLAGS_END};
const cli_flag_spec cli_projection_flags[] = {
    {"--projection", CLI_TEXT, "P",
     "sky projection: fisheye-equidistant, fisheye-equisolid, equirectangular, kannala-brandt, "
     "fisheye-polynomial, pinhole",
     "fisheye-equidistant", NULL},
    {"--fov-deg", CLI_NUMBER, "F", "field of view of the fisheye circle", "180", NULL},
    {"--north-deg", CLI_NUMBER, "A", "azimuth at the top (fisheye) or left edge of the image", "0",
     NULL},
    {"--calib", CLI_TEXT, "FILE", "OpenCV YAML/JSON with K and D (kannala-brandt, pinhole)", NULL,
     NULL},
    {"--center-offset-px", CLI_TEXT, "X,Y", "fisheye optical centre minus the image centre, pixels",
     "0,0", NULL},
    {"--radius-px", CLI_NUMBER, "R",
     "fisheye image-circle radius in pixels (0: half the smaller side)", "0", NULL},
    {"--radial-poly", CLI_TEXT, "C1,..",
     "fisheye-polynomial: r/R = C1·θ + C2·θ² + … (θ in radians, up to 6)", NULL, NULL},
    {"--mirrored", CLI_SWITCH, NULL, "the image is a map of the sky (east right of north)", NULL,
     NULL},
    CLI_FLAGS_END};
const cli_flag_spec cli_sky_model_flags[] = {
    {"--sky-model", CLI_TEXT, "M", "sky model: preetham, hosek-wilkie", NULL, NULL},
    {"--ground-albedo", CLI_NUMBER, "A", "Hosek–Wilkie ground albedo, 0–1", NULL, NULL},
    CLI_FLAGS_END};
const cli_flag_spec cli_image_save_flags[] = {
    {"--compression", CLI_TEXT, "C", "EXR outputs: none, rle, zips, zip or piz (all lossless)",
     NULL, NULL},
    {"--png-level", CLI_INTEGER, "L", "PNG outputs: zlib level 0 (store) to 9", NULL, NULL},
    CLI_FLAGS_END};

int cli_parse_image_save(const char* command, int argc, char** argv,
                         aerial_image_save_options* options) {
  const char* compression = cli_flag(argc, argv, "--compression");
  int level, rc;
  aerial_image_save_options_defaults(options);
  if (compression &&
      aerial_exr_compression_from_name(compression, &options->exr_compression) != AERIAL_OK)
    return cli_usage_error(command, "--compression = '%s': expected none, rle, zips, zip or piz",
                           cli_excerpt(compression));
  level = options->png_level;
  if ((rc = cli_int(command, argc, argv, "--png-level", 0, &level))) return rc;
  if (level < 0 || level > 9)
    return cli_usage_error(command, "--png-level = %d: expected a zlib level 0 to 9", level);
  options->png_level = level;
  return 0;
}

const cli_flag_spec cli_json_flag[] = {
    {"--json", CLI_SWITCH, NULL, "print one JSON object on stdout", NULL, NULL}, CLI_FLAGS_END};

int cli_parse_atmosphere(const char* command, int argc, char** argv, int with_turbidity,
                         aerial_atmosphere* atm) {
  int rc;
  const char* model;
  aerial_atmosphere_defaults(atm);
  if (with_turbidity && (rc = cli_double(command, argc, argv, "--turbidity", 0, &atm->turbidity)))
    return rc;
  if ((rc = cli_double(command, argc, argv, "--height-m", 0, &atm->observer_height_m))) return rc;
  model = cli_flag(argc, argv, "--model");
  if (!model && cli_has(argc, argv, "--model"))
    return cli_usage_error(command, "--model needs a value (morales2014, zhao or preetham1999)");
  if (model) {
    aerial_status s = aerial_scattering_model_from_name(model, &atm->scattering_model);
    if (s != AERIAL_OK) return cli_status_error(command, s);
  }
  return 0;
}

int cli_is_profile_path(const char* value) {
  const size_t n = strlen(value);
  if (strchr(value, '/') != NULL) return 1;
  return n >= 5 && tolower((unsigned char)value[n - 5]) == '.' &&
         tolower((unsigned char)value[n - 4]) == 'j' &&
         tolower((unsigned char)value[n - 3]) == 's' &&
         tolower((unsigned char)value[n - 2]) == 'o' && tolower((unsigned char)value[n - 1]) == 'n';
}

int cli_load_camera(const char* command, int argc, char** argv, aerial_context* ctx,
                    aerial_camera_profile** profile) {
  const char* name = cli_flag(argc, argv, "--camera");
  /* --camera-csv only where the command takes it (apply, lut, attenuation) */
  const char* csv =
      cli_find_flag(cli_current(), "--camera-csv") ? cli_flag(argc, argv, "--camera-csv") : NULL;
  aerial_status s = AERIAL_OK;
  aerial_camera_profile* p = NULL;
  char sensitivity[64] = "";
  if (profile) *profile = NULL;
  if (!name && cli_has(argc, argv, "--camera"))
    return cli_usage_error(command,
                           "--camera needs a value (a built-in camera name or a .json "
                           "camera profile)");
  if (name && csv) return cli_usage_error(command, "give --camera or --camera-csv, not both");
  if (name && cli_is_profile_path(name)) {
    if ((s = aerial_camera_profile_load(ctx, name, &p)) != AERIAL_OK)
      return cli_status_error(command, s);
    if ((s = aerial_camera_profile_sensitivity(p, sensitivity, sizeof sensitivity)) != AERIAL_OK) {
      aerial_camera_profile_destroy(p);
      return cli_status_error(command, s);
    }
    name = sensitivity[0] ? sensitivity : NULL;
  }
  if (name) {
    if (ctx) {
      s = aerial_context_set_camera(ctx, name);
    } else { /* no context to set: the name is still checked */
      aerial_context* check = NULL;
      s = aerial_context_create(NULL, &check);
      if (s == AERIAL_OK) s = aerial_context_set_camera(check, name);
      aerial_context_destroy(check);
    }
  }
  if (csv) s = aerial_context_load_camera_csv(ctx, csv);
  if (s != AERIAL_OK) {
    aerial_camera_profile_destroy(p);
    return cli_status_error(command, s);
  }
  if (profile)
    *profile = p;
  else
    aerial_camera_profile_destroy(p);
  return 0;
}

int cli_apply_camera(const char* command, int argc, char** argv, aerial_context* ctx) {
  return cli_load_camera(command, argc, argv, ctx, NULL);
}

int cli_parse_frame_projection(const char* command, int argc, char** argv, int width, int height,
                               const aerial_camera_profile* profile, aerial_projection* p) {
  static const char* const geometry_flags[] = {"--projection",  "--fov-deg",          "--north-deg",
                                               "--calib",       "--center-offset-px", "--radius-px",
                                               "--radial-poly", "--mirrored"};
  aerial_camera_profile_info info;
  aerial_status s;
  size_t i;
  if (!profile) return cli_parse_projection(command, argc, argv, width, height, p);
  info.struct_size = sizeof info;
  if ((s = aerial_camera_profile_describe(profile, &info)) != AERIAL_OK)
    return cli_status_error(command, s);
  if (!info.has_geometry) return cli_parse_projection(command, argc, argv, width, height, p);
  for (i = 0; i < sizeof geometry_flags / sizeof geometry_flags[0]; ++i)
    if (cli_has(argc, argv, geometry_flags[i]))
      return cli_usage_error(command,
                             "%s: the --camera profile gives the geometry (drop the flag, "
                             "or the profile's \"geometry\")",
                             geometry_flags[i]);
  aerial_projection_defaults(p);
  if ((s = aerial_camera_profile_projection(profile, p)) != AERIAL_OK)
    return cli_status_error(command, s);
  if (p->width != width || p->height != height)
    return cli_usage_error(command,
                           "the --camera profile's geometry is for %dx%d frames, this "
                           "frame is %dx%d",
                           (int)p->width, (int)p->height, width, height);
  return 0;
}

int cli_parse_projection(const char* command, int argc, char** argv, int width, int height,
                         aerial_projection* p) {
  const char* name = cli_flag(argc, argv, "--projection");
  const char* calib = cli_flag(argc, argv, "--calib");
  double fov_deg = cli_default_number("--fov-deg"), north_deg = cli_default_number("--north-deg");
  int rc;
  aerial_projection_defaults(p);
  p->width = width;
  p->height = height;
  if (name) {
    aerial_status s = aerial_projection_kind_from_name(name, &p->kind);
    if (s != AERIAL_OK) return cli_status_error(command, s);
  }
  if ((rc = cli_double(command, argc, argv, "--fov-deg", 0, &fov_deg))) return rc;
  if ((rc = cli_double(command, argc, argv, "--north-deg", 0, &north_deg))) return rc;
  p->fov_rad = fov_deg * 3.14159265358979323846 / 180.0;
  p->north_rad = north_deg * 3.14159265358979323846 / 180.0;
  {
    const char* offset = cli_flag(argc, argv, "--center-offset-px");
    const char* poly = cli_flag(argc, argv, "--radial-poly");
    int n = 0;
    if (offset) {
      if ((rc = cli_double_list(command, "--center-offset-px", offset, p->center_offset_px, 2, &n)))
        return rc;
      if (n != 2) return cli_usage_error(command, "--center-offset-px: expected two numbers X,Y");
    }
    if ((rc = cli_double(command, argc, argv, "--radius-px", 0, &p->radius_px))) return rc;
    if (poly) {
      if ((rc = cli_double_list(command, "--radial-poly", poly, p->radial_polynomial, 6, &n)))
        return rc;
    }
    if ((poly != NULL) != (p->kind == AERIAL_PROJECTION_KIND_FISHEYE_POLYNOMIAL))
      return cli_usage_error(command, "--radial-poly goes with --projection fisheye-polynomial");
    p->mirrored = cli_has(argc, argv, "--mirrored");
  }
  if (p->kind == AERIAL_PROJECTION_KIND_KANNALA_BRANDT ||
      p->kind == AERIAL_PROJECTION_KIND_PINHOLE) {
    aerial_status s;
    const int32_t kind = p->kind;
    if (!calib)
      return cli_usage_error(command, "--projection %s needs --calib FILE",
                             kind == AERIAL_PROJECTION_KIND_PINHOLE ? "pinhole" : "kannala-brandt");
    s = aerial_projection_load_calibration(p, calib);
    if (s != AERIAL_OK) return cli_status_error(command, s);
    p->kind = kind; /* the file's K and D, read for either model */
  }
  return 0;
}

int cli_parse_sky_model(const char* command, int argc, char** argv, int32_t* sky_model,
                        double* ground_albedo) {
  const char* name = cli_flag(argc, argv, "--sky-model");
  int rc;
  if (name) {
    if (strcmp(name, "preetham") == 0)
      *sky_model = AERIAL_SKY_MODEL_PREETHAM;
    else if (strcmp(name, "hosek-wilkie") == 0)
      *sky_model = AERIAL_SKY_MODEL_HOSEK_WILKIE;
    else
      return cli_usage_error(command, "--sky-model '%s': expected preetham or hosek-wilkie",
                             cli_excerpt(name));
  } else if (cli_has(argc, argv, "--sky-model")) {
    return cli_usage_error(command, "--sky-model needs a value (preetham or hosek-wilkie)");
  }
  if (ground_albedo && (rc = cli_double(command, argc, argv, "--ground-albedo", 0, ground_albedo)))
    return rc;
  return 0;
}

const char* cli_sky_model_title(int32_t sky_model) {
  return sky_model == AERIAL_SKY_MODEL_HOSEK_WILKIE ? "Hosek–Wilkie" : "Preetham";
}

/* ---- JSON ---- */
static void json_sep(cli_json* j, const char* key) {
  if (j->depth > 0) {
    if (!j->first[j->depth]) fputc(',', stdout);
    j->first[j->depth] = 0;
  }
  if (key) {
    json_string(NULL, NULL, key);
    fputc(':', stdout);
  }
}

static void json_escape(const char* s) {
  fputc('"', stdout);
  for (; *s; ++s) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') {
      fputc('\\', stdout);
      fputc(c, stdout);
    } else if (c == '\n')
      fputs("\\n", stdout);
    else if (c < 0x20)
      printf("\\u%04x", c);
    else
      fputc(c, stdout);
  }
  fputc('"', stdout);
}

void json_begin_object(cli_json* j, const char* key) {
  json_sep(j, key);
  fputc('{', stdout);
  j->first[++j->depth] = 1;
}
void json_end_object(cli_json* j) {
  fputc('}', stdout);
  --j->depth;
}
void json_begin_array(cli_json* j, const char* key) {
  json_sep(j, key);
  fputc('[', stdout);
  j->first[++j->depth] = 1;
}
void json_end_array(cli_json* j) {
  fputc(']', stdout);
  --j->depth;
}
void json_string(cli_json* j, const char* key, const char* value) {
  if (j) json_sep(j, key);
  json_escape(value ? value : "");
}
void json_number(cli_json* j, const char* key, double value) {
  json_sep(j, key);
  if (isfinite(value))
    printf("%.10g", value);
  else
    fputs("null", stdout);
}
void json_int(cli_json* j, const char* key, long long value) {
  json_sep(j, key);
  printf("%lld", value);
}
void json_bool(cli_json* j, const char* key, int value) {
  json_sep(j, key);
  fputs(value ? "true" : "false", stdout);
}
void json_numbers(cli_json* j, const char* key, const double* values, int count) {
  int i;
  json_begin_array(j, key);
  for (i = 0; i < count; ++i) json_number(j, NULL, values[i]);
  json_end_array(j);
}
void json_finish(cli_json* j) {
  (void)j;
  fputc('\n', stdout);
  fflush(stdout);
}
