/* Shared helpers of the aerial CLI: flag parsing, error reporting, JSON output.
 * Written against aerial.h only. Exit codes (docs/cli.md): 0 ok, 2 bad usage/input, 1 other failure. */
#ifndef AERIAL_CLI_H
#define AERIAL_CLI_H

#include <stdio.h>

#include "aerial/aerial.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAILURE 1
#define CLI_EXIT_USAGE 2

/* Value following --name (as "--name VALUE" or "--name=VALUE"), or NULL. */
const char* cli_flag(int argc, char** argv, const char* name);
/* 1 if --name is present (with or without value). */
int cli_has(int argc, char** argv, const char* name);
/* First argument that is not a flag or a flag's value (flags listed in value_flags take a value),
 * or NULL. value_flags: NULL-terminated list like {"--depth", "--turbidity", NULL}. */
const char* cli_positional(int argc, char** argv, const char* const* value_flags);
/* Reject any --flag not in known (NULL-terminated); prints the error. 0 = ok, else CLI_EXIT_USAGE.
 */
int cli_check_flags(const char* command, int argc, char** argv, const char* const* known);

/* Parse --name as a double. Returns 0 and sets *out; if absent: required → error (exit code
 * returned), optional → *out untouched and 0. Errors print "aerial CMD: --name: ..." to stderr. */
int cli_double(const char* command, int argc, char** argv, const char* name, int required,
               double* out);
int cli_int(const char* command, int argc, char** argv, const char* name, int required, int* out);
/* Comma-separated doubles ("1,2,3") into out (capacity); *count gets the number. */
int cli_double_list(const char* command, const char* flag, const char* text, double* out,
                    int capacity, int* count);

/* Print "aerial CMD: message" to stderr and return CLI_EXIT_USAGE. fmt is a literal (checked). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int cli_usage_error(const char* command, const char* fmt, ...);
/* Print "aerial CMD: STATUS_NAME: aerial_last_error()" and map the status to an exit code. */
int cli_status_error(const char* command, aerial_status status);

/* Common option groups. Each returns 0 or an exit code after printing the error. */
int cli_parse_atmosphere(const char* command, int argc, char** argv, aerial_atmosphere* atm);
int cli_apply_camera(const char* command, int argc, char** argv, aerial_context* ctx);
/* --projection, --fov-deg, --north-deg, --calib for an image of width×height. */
int cli_parse_projection(const char* command, int argc, char** argv, int width, int height,
                         aerial_projection* projection);

/* --sky-model preetham|hosek-wilkie into *sky_model and --ground-albedo A into *ground_albedo
 * (either may be NULL when the command does not take it); absent flags leave the value as is.
 * The albedo's range is checked by the library (its status message). */
int cli_parse_sky_model(const char* command, int argc, char** argv, int32_t* sky_model,
                        double* ground_albedo);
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
