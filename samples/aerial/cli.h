/* Shared helpers of the aerial CLI: flag parsing, error reporting, JSON output.
 * Written against aerial.h only. Exit codes (docs/cli.md): 0 ok, 2 bad usage/input, 1 other
 * failure. */
#ifndef AERIAL_CLI_H
#define AERIAL_CLI_H

#include <stdio.h>

#include "aerial/aerial.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAILURE 1
#define CLI_EXIT_USAGE 2

/* ---- Flag tables ------------------------------------------------------------------------------
 * Each subcommand declares one table of its flags (cli_command); from it come the unknown-flag
 * check, the positional lookup (which flags take a value) and the --help text. Every cli_flag /
 * cli_has / cli_double / cli_int call is checked against the running command's table: reading a
 * flag the table does not declare (or, e.g., a number from a switch) is an internal error that
 * aborts, so the table cannot drift from the parsing. --help is implicit in every table. */
typedef enum cli_kind {
  CLI_SWITCH,  /* takes no value (--exact) */
  CLI_NUMBER,  /* a finite number (cli_double) */
  CLI_INTEGER, /* an integer (cli_int; cli_double or cli_flag for commands' own checks) */
  CLI_TEXT,    /* a name, list, time or path (cli_flag) */
  CLI_INCLUDE  /* not a flag: includes the entries of the shared table `group` */
} cli_kind;

typedef struct cli_flag_spec {
  const char* name; /* "--turbidity" or "-o"; NULL ends a table */
  cli_kind kind;
  const char* metavar; /* what --help shows for the value ("T", "R,G,B"); NULL for a switch */
  const char* help;    /* one line */
  const char* def;     /* the default as --help shows it, or NULL (see cli_command.defaults) */
  const struct cli_flag_spec* group; /* CLI_INCLUDE only */
} cli_flag_spec;

#define CLI_FLAGS_END \
  { NULL, CLI_SWITCH, NULL, NULL, NULL, NULL }
#define CLI_FLAGS_INCLUDE(table) \
  { "", CLI_INCLUDE, NULL, NULL, NULL, table }

typedef struct cli_command {
  const char* name;  /* the subcommand, as in error messages */
  const char* usage; /* the synopsis after "usage: aerial ": positionals, required flags and
                        alternatives; every flag it names must be in the table; lines after the
                        first start with 7 spaces */
  const cli_flag_spec* flags;
  const char* notes; /* explanatory lines printed after the table, or NULL */
  /* Defaults that come from the library (aerial_*_defaults): writes flag's default into buf and
     returns 1, or returns 0 (then spec->def, if any, is shown). May be NULL. */
  int (*defaults)(const char* flag, char* buf, size_t cap);
} cli_command;

#define CLI_CONTINUE (-1)
/* Starts a subcommand: makes spec the table that every later parse call is checked against;
 * with --help prints the help on stdout and returns 0; an unknown or repeated flag prints the
 * error and returns CLI_EXIT_USAGE; else CLI_CONTINUE. */
int cli_begin(const cli_command* spec, int argc, char** argv);
/* The help text generated from spec: usage, the flag table (with defaults), the notes. */
void cli_print_help(const cli_command* spec, FILE* f);
/* The entry for name in spec's table (groups included), or NULL. */
const cli_flag_spec* cli_find_flag(const cli_command* spec, const char* name);
/* The running command (set by cli_begin), or NULL. */
const cli_command* cli_current(void);
/* The numeric default of name in the running command's table (its `def`; aborts when the flag or
 * a numeric default is missing), so that a literal default is written once, in the table. */
double cli_default_number(const char* name);

/* Shared flag groups for CLI_FLAGS_INCLUDE, read by the cli_parse_* helpers below. */
extern const cli_flag_spec cli_atmosphere_flags[]; /* --height-m, --model (not --turbidity) */
extern const cli_flag_spec cli_camera_flags[];     /* --camera NAME|FILE, --camera-csv FILE */
/* --camera FILE|NAME alone (estimate, track: a camera profile, docs/camera_profile.md) */
extern const cli_flag_spec cli_camera_profile_flags[];
/* --projection, --fov-deg, --north-deg, --calib */
extern const cli_flag_spec cli_projection_flags[];
extern const cli_flag_spec cli_sky_model_flags[]; /* --sky-model, --ground-albedo */
extern const cli_flag_spec cli_json_flag[];       /* --json */
/* --compression C (EXR outputs), --png-level L (PNG outputs) */
extern const cli_flag_spec cli_image_save_flags[];

/* Value following --name (as "--name VALUE" or "--name=VALUE"), or NULL. */
const char* cli_flag(int argc, char** argv, const char* name);
/* 1 if --name is present (with or without value). */
int cli_has(int argc, char** argv, const char* name);
/* First argument that is not a flag or a flag's value (the flags of spec's table that take a
 * value), or NULL. */
const char* cli_positional(int argc, char** argv, const cli_command* spec);
/* Every such argument, in order: the first cap into out; returns how many there are. */
int cli_positionals(int argc, char** argv, const cli_command* spec, const char** out, int cap);
/* Reject any --flag not in spec's table (and any flag given twice); prints the error. 0 = ok, else
 * CLI_EXIT_USAGE. (cli_begin calls it.) */
int cli_check_flags(const cli_command* spec, int argc, char** argv);

/* Parse --name as a double. Returns 0 and sets *out; if absent: required → error (exit code
 * returned), optional → *out untouched and 0. Errors print "aerial CMD: --name: ..." to stderr. */
int cli_double(const char* command, int argc, char** argv, const char* name, int required,
               double* out);
int cli_int(const char* command, int argc, char** argv, const char* name, int required, int* out);
/* Comma-separated doubles ("1,2,3") into out (capacity); *count gets the number. */
int cli_double_list(const char* command, const char* flag, const char* text, double* out,
                    int capacity, int* count);

/* Arguments longer than this are refused by cli_begin (naming the argument's position): no later
 * message can echo more. A path is at most PATH_MAX (4096) bytes. */
#define CLI_MAX_ARG_BYTES 4096
/* An input as messages quote it: s itself when at most CLI_EXCERPT_BYTES long, else its first
 * CLI_EXCERPT_BYTES bytes (at a UTF-8 boundary), "…" and its length. The result lives in one of
 * four static buffers, reused in turn (enough for one message). */
#define CLI_EXCERPT_BYTES 64
const char* cli_excerpt(const char* s);

/* Input files of the CLI's own readers (CSV tables): opened for reading, a regular file (not a
 * FIFO, a device such as /dev/zero, or a directory) of at most cap_bytes bytes. NULL after printing
 * "aerial CMD: PATH: why" (the exit code is then CLI_EXIT_USAGE). */
FILE* cli_open_input(const char* command, const char* path, long long cap_bytes);
/* The next line of f into line (capacity bytes, NUL-terminated, the newline removed): 1 for a line,
 * 0 at the end of the file, -1 for a line longer than capacity - 1 bytes (never split), -2 for a
 * line holding a NUL byte; the caller reports -1 and -2 as errors with the line number. */
int cli_read_line(FILE* f, char* line, size_t capacity);

/* Print "aerial CMD: message" to stderr and return CLI_EXIT_USAGE. fmt is a literal (checked). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int cli_usage_error(const char* command, const char* fmt, ...);
/* Print "aerial CMD: STATUS_NAME: aerial_last_error()" and map the status to an exit code. */
int cli_status_error(const char* command, aerial_status status);

/* Images: a new owned image (*image; NULL on failure) and a view of its pixels (*view, zeroed on
 * failure). Release with aerial_image_destroy(*image). cli_image_load decodes with the context's
 * pixel limit and threads (context NULL: the default limit, all cores). */
aerial_status cli_image_load(const aerial_context* context, const char* path, aerial_image** image,
                             aerial_image_view* view);
aerial_status cli_image_create(int32_t width, int32_t height, int32_t format, int32_t transfer,
                               aerial_image** image, aerial_image_view* view);

/* Common option groups. Each returns 0 or an exit code after printing the error. */
/* Defaults, then --turbidity (only when with_turbidity: a command whose table has it), --height-m,
 * --model. */
int cli_parse_atmosphere(const char* command, int argc, char** argv, int with_turbidity,
                         aerial_atmosphere* atm);
int cli_apply_camera(const char* command, int argc, char** argv, aerial_context* ctx);
/* --camera NAME|FILE (and --camera-csv where the command takes it): a value with a '/' or ending in
 * .json is a camera profile (docs/camera_profile.md), loaded into *profile (NULL when none; the
 * caller destroys it) with its "sensitivity" set on ctx; else a built-in sensitivity name set on
 * ctx (ctx NULL: only checked). profile NULL: the profile's sensitivity is used, the rest dropped
 * (cli_apply_camera). */
int cli_load_camera(const char* command, int argc, char** argv, aerial_context* ctx,
                    aerial_camera_profile** profile);
/* 1 when a --camera value names a profile file. */
int cli_is_profile_path(const char* value);
/* The projection of a frame: the profile's geometry when it has one (then no projection flag may be
 * given, and its size must be the frame's), else cli_parse_projection. */
int cli_parse_frame_projection(const char* command, int argc, char** argv, int width, int height,
                               const aerial_camera_profile* profile, aerial_projection* projection);
/* --projection, --fov-deg, --north-deg, --calib for an image of width×height. */
int cli_parse_projection(const char* command, int argc, char** argv, int width, int height,
                         aerial_projection* projection);

/* --sky-model preetham|hosek-wilkie into *sky_model and --ground-albedo A into *ground_albedo
 * (either may be NULL when the command does not take it); absent flags leave the value as is.
 * The albedo's range is checked by the library (its status message). */
int cli_parse_sky_model(const char* command, int argc, char** argv, int32_t* sky_model,
                        double* ground_albedo);
/* The library's save defaults, then --compression and --png-level (cli_image_save_flags). */
int cli_parse_image_save(const char* command, int argc, char** argv,
                         aerial_image_save_options* options);
/* "Preetham" / "Hosek–Wilkie" for human output. */
const char* cli_sky_model_title(int32_t sky_model);

/* Minimal JSON writer on stdout. */
typedef struct cli_json {
  int depth;
  int first[16];
} cli_json;
void json_begin_object(cli_json* j, const char* key); /* key NULL for top level / array items */
void json_end_object(cli_json* j);
void json_begin_array(cli_json* j, const char* key);
void json_end_array(cli_json* j);
void json_string(cli_json* j, const char* key, const char* value);
void json_number(cli_json* j, const char* key, double value); /* non-finite → null */
void json_int(cli_json* j, const char* key, long long value);
void json_bool(cli_json* j, const char* key, int value);
void json_numbers(cli_json* j, const char* key, const double* values, int count);
void json_finish(cli_json* j); /* newline */

#endif
