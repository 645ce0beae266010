#include "cli.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const char* match_flag(const char* arg, const char* name) {
  size_t n = strlen(name);
  if (strncmp(arg, name, n) != 0) return NULL;
  if (arg[n] == '\0') return arg + n;
  if (arg[n] == '=') return arg + n + 1;
  return NULL;
}

/* A negative number or list as a value ("-5", "-1,1,1", "-.5e3"): '-' then a digit or '.'. */
static int is_negative_value(const char* a) {
  return a[0] == '-' && (isdigit((unsigned char)a[1]) || (a[1] == '.' && isdigit((unsigned char)a[2])));
}

/* An argument that is a flag, not a value ("--model --turbidity 3": --model has no value). */
static int is_flag(const char* a) { return a[0] == '-' && a[1] != '\0' && !is_negative_value(a); }

const char* cli_flag(int argc, char** argv, const char* name) {
  int i;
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
  for (i = 1; i < argc; ++i)
    if (match_flag(argv[i], name)) return 1;
  return 0;
}

static int takes_value(const char* arg, const char* const* value_flags) {
  int k;
  if (!value_flags || strchr(arg, '=')) return 0;
  for (k = 0; value_flags[k]; ++k)
    if (strcmp(arg, value_flags[k]) == 0) return 1;
  return 0;
}

const char* cli_positional(int argc, char** argv, const char* const* value_flags) {
  int i;
  for (i = 1; i < argc; ++i) {
    if (argv[i][0] == '-' && argv[i][1] != '\0') {
      if (takes_value(argv[i], value_flags)) ++i;
      continue;
    }
    return argv[i];
  }
  return NULL;
}

int cli_check_flags(const char* command, int argc, char** argv, const char* const* known) {
  int i, k;
  for (i = 1; i < argc; ++i) {
    const char* a = argv[i];
    int ok = 0;
    if (a[0] != '-' || a[1] == '\0') continue;
    if (is_negative_value(a)) continue; /* "-5", "-1,1,1": a value, not a flag */
    if (a[1] != '-' && strcmp(a, "-o") != 0) {
      char* end;
      strtod(a, &end);
      if (*end == '\0') continue;
    }
    for (k = 0; known[k]; ++k) {
      size_t n = strlen(known[k]);
      if (strncmp(a, known[k], n) == 0 && (a[n] == '\0' || a[n] == '=')) {
        int j;
        ok = 1;
        /* a repeated flag would silently keep its first value */
        for (j = 1; j < i; ++j)
          if (strncmp(argv[j], known[k], n) == 0 && (argv[j][n] == '\0' || argv[j][n] == '='))
            return cli_usage_error(command, "flag '%s' given more than once", known[k]);
      }
    }
    if (!ok)
      return cli_usage_error(command, "unknown flag '%s' (see 'aerial %s --help')", a, command);
  }
  return 0;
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

int cli_status_error(const char* command, aerial_status status) {
  fprintf(stderr, "aerial %s: %s: %s\n", command, aerial_status_name(status), aerial_last_error());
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
  const char* v = cli_flag(argc, argv, name);
  char* end;
  double d;
  if (!v) {
    if (cli_has(argc, argv, name)) return cli_usage_error(command, "%s needs a value", name);
    if (required) return cli_usage_error(command, "%s is required", name);
    return 0;
  }
  d = strtod(v, &end);
  if (end == v || *end != '\0' || !isfinite(d))
    return cli_usage_error(command, "%s '%s': expected a finite number", name, v);
  *out = d;
  return 0;
}

int cli_int(const char* command, int argc, char** argv, const char* name, int required, int* out) {
  double d = 0;
  int rc = cli_double(command, argc, argv, name, required, &d);
  if (rc) return rc;
  if (!cli_flag(argc, argv, name)) return 0;
  if (d != floor(d) || d < -2147483648.0 || d > 2147483647.0)
    return cli_usage_error(command, "%s '%s': expected an integer in [-2147483648, 2147483647]",
                           name, cli_flag(argc, argv, name));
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
                             text);
    if (n >= capacity) return cli_usage_error(command, "%s: more than %d values", flag, capacity);
    out[n++] = d;
    p = end;
    if (*p == ',')
      ++p;
    else if (*p != '\0')
      return cli_usage_error(command, "%s '%s': expected comma-separated finite numbers", flag,
                             text);
  }
  if (n == 0) return cli_usage_error(command, "%s: no values", flag);
  *count = n;
  return 0;
}

int cli_parse_atmosphere(const char* command, int argc, char** argv, aerial_atmosphere* atm) {
  int rc;
  const char* model;
  aerial_atmosphere_defaults(atm);
  if ((rc = cli_double(command, argc, argv, "--turbidity", 0, &atm->turbidity))) return rc;
  if ((rc = cli_double(command, argc, argv, "--height-m", 0, &atm->observer_height_m))) return rc;
  model = cli_flag(argc, argv, "--model");
  if (!model && cli_has(argc, argv, "--model"))
    return cli_usage_error(command, "--model needs a value (morales2014, zhao or preetham1999)");
  if (model) {
    aerial_status s = aerial_scattering_model_from_name(model, &atm->model);
    if (s != AERIAL_OK) return cli_status_error(command, s);
  }
  return 0;
}

int cli_apply_camera(const char* command, int argc, char** argv, aerial_context* ctx) {
  const char* name = cli_flag(argc, argv, "--camera");
  const char* csv = cli_flag(argc, argv, "--camera-csv");
  aerial_status s = AERIAL_OK;
  if (name && csv) return cli_usage_error(command, "give --camera or --camera-csv, not both");
  if (name) s = aerial_context_set_camera(ctx, name);
  if (csv) s = aerial_context_load_camera_csv(ctx, csv);
  if (s != AERIAL_OK) return cli_status_error(command, s);
  return 0;
}

int cli_parse_projection(const char* command, int argc, char** argv, int width, int height,
                         aerial_projection* p) {
  const char* name = cli_flag(argc, argv, "--projection");
  const char* calib = cli_flag(argc, argv, "--calib");
  double fov_deg = 180.0, north_deg = 0.0;
  int rc;
  aerial_projection_defaults(p);
  p->width = width;
  p->height = height;
  if (name) {
    aerial_status s = aerial_projection_from_name(name, &p->kind);
    if (s != AERIAL_OK) return cli_status_error(command, s);
  }
  if ((rc = cli_double(command, argc, argv, "--fov-deg", 0, &fov_deg))) return rc;
  if ((rc = cli_double(command, argc, argv, "--north-deg", 0, &north_deg))) return rc;
  p->fov_rad = fov_deg * 3.14159265358979323846 / 180.0;
  p->north_rad = north_deg * 3.14159265358979323846 / 180.0;
  if (p->kind == AERIAL_PROJECTION_KANNALA_BRANDT) {
    aerial_status s;
    if (!calib) return cli_usage_error(command, "--projection kannala-brandt needs --calib FILE");
    s = aerial_projection_load_calibration(p, calib);
    if (s != AERIAL_OK) return cli_status_error(command, s);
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
      return cli_usage_error(command, "--sky-model '%s': expected preetham or hosek-wilkie", name);
  } else if (cli_has(argc, argv, "--sky-model")) {
    return cli_usage_error(command, "--sky-model needs a value (preetham or hosek-wilkie)");
  }
  if (ground_albedo &&
      (rc = cli_double(command, argc, argv, "--ground-albedo", 0, ground_albedo)))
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
