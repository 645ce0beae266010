// Fuzz target: the CLI's shared flag parser (samples/aerial/cli.c, compiled into this target; no
// process is spawned). The input is split at NUL and newline bytes into an argv (at most 32
// arguments, "aerial" first), then run through every parse function the subcommands use: flag
// checking against a flag table (cli_begin, cli_check_flags), the generated help, positional
// lookup, --flag / --flag=value, doubles, ints, number lists, the atmosphere, the sky model and
// the projection. Every call must return 0 or an exit code (CLI_EXIT_USAGE / CLI_EXIT_FAILURE),
// never crash (a parse of a flag the table lacks aborts) or read past an argument, and a value it
// accepts must be what the range checks promise. --calib and --camera-csv values are replaced by
// a missing file, so no input makes the parser open /dev/stdin or a FIFO and hang.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

extern "C" {
#include "samples/aerial/cli.h"
}

namespace {
[[noreturn]] void die(const char* what, const std::vector<std::string>& args) {
  std::fprintf(stderr, "fuzz_cli_args: %s; argv:", what);
  for (const auto& a : args) std::fprintf(stderr, " [%s]", a.c_str());
  std::fputc('\n', stderr);
  std::abort();
}
bool exit_code(int rc) { return rc == 0 || rc == CLI_EXIT_USAGE || rc == CLI_EXIT_FAILURE; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The parser's messages go to stderr: thousands of them per run would bury the test log
  // (AERIAL_FUZZ_VERBOSE=1 keeps them).
  static const bool quiet = [] {
    if (!std::getenv("AERIAL_FUZZ_VERBOSE"))
      return std::freopen("/dev/null", "w", stderr) != nullptr;
    return false;
  }();
  (void)quiet;
  std::vector<std::string> args{"aerial"};
  std::string cur;
  for (std::size_t i = 0; i < size && args.size() < 32; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (args.size() < 32) args.push_back(cur);
  for (std::size_t i = 1; i < args.size(); ++i) {
    // a file the parser may open: never one the input names
    const bool file_flag = args[i - 1] == "--calib" || args[i - 1] == "--camera-csv";
    if (file_flag || args[i].rfind("--calib=", 0) == 0 || args[i].rfind("--camera-csv=", 0) == 0)
      args[i] = file_flag ? "/nonexistent/fuzz.yaml"
                          : args[i].substr(0, args[i].find('=') + 1) + "/nonexistent/fuzz.yaml";
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  const int argc = static_cast<int>(args.size());
  char** av = argv.data();

  // One flag table, as a subcommand declares it (the parse calls below are checked against it:
  // a flag read but not declared aborts, which this target would report as a crash).
  static const cli_flag_spec flags[] = {
      {"--turbidity", CLI_NUMBER, "T", "turbidity", nullptr, nullptr},
      CLI_FLAGS_INCLUDE(cli_atmosphere_flags),
      CLI_FLAGS_INCLUDE(cli_projection_flags),
      CLI_FLAGS_INCLUDE(cli_sky_model_flags),
      {"--samples", CLI_INTEGER, "N", "samples", nullptr, nullptr},
      {"--seed", CLI_INTEGER, "S", "seed", "1", nullptr},
      {"--airlight", CLI_TEXT, "R,G,B", "airlight", nullptr, nullptr},
      {"--size", CLI_INTEGER, "W", "size", nullptr, nullptr},
      {"--exact", CLI_SWITCH, nullptr, "a switch", nullptr, nullptr},
      {"-o", CLI_TEXT, "FILE", "output", nullptr, nullptr},
      CLI_FLAGS_INCLUDE(cli_json_flag),
      CLI_FLAGS_END};
  static const cli_command spec = {"fuzz", "fuzz [flags]", flags, nullptr, nullptr};
  static const char* const names[] = {
      "--turbidity", "--height-m", "--model",     "--projection",    "--fov-deg",
      "--north-deg", "--calib",    "--sky-model", "--ground-albedo", "--samples",
      "--seed",      "--airlight", "--size",      "--exact",         "-o",
      "--json",      nullptr};
  // cli_begin prints the help on stdout for --help: run it without the arguments then (it still
  // makes the table current) and print the help into /dev/null instead
  bool help = false;
  for (int i = 1; i < argc; ++i)
    help = help || (std::strncmp(av[i], "--help", 6) == 0 && (av[i][6] == '\0' || av[i][6] == '='));
  int rc = cli_begin(&spec, help ? 1 : argc, av);
  if (rc != CLI_CONTINUE && !exit_code(rc)) die("cli_begin: not an exit code", args);
  if (help) {
    if (std::FILE* null = std::fopen("/dev/null", "w")) {
      cli_print_help(&spec, null);
      std::fclose(null);
    }
  }
  rc = cli_check_flags(&spec, argc, av);
  if (!exit_code(rc)) die("cli_check_flags: not an exit code", args);

  const char* pos = cli_positional(argc, av, &spec);
  if (pos) {
    bool found = false;
    for (int i = 1; i < argc; ++i) found = found || pos == av[i];
    if (!found) die("cli_positional: not one of the arguments", args);
  }
  for (const char* const* f = names; *f; ++f) {
    if (cli_find_flag(&spec, *f)->kind == CLI_SWITCH) {
      (void)cli_has(argc, av, *f);
      continue;
    }
    const char* v = cli_flag(argc, av, *f);
    if (v) {
      bool inside = false;  // a pointer into one of the arguments
      for (int i = 1; i < argc; ++i)
        inside = inside || (v >= av[i] && v <= av[i] + std::strlen(av[i]));
      if (!inside) die("cli_flag: value outside the arguments", args);
      if (!cli_has(argc, av, *f)) die("cli_flag found a value cli_has does not see", args);
    }
  }

  double d = 12345.0;
  rc = cli_double("fuzz", argc, av, "--turbidity", 0, &d);
  if (!exit_code(rc)) die("cli_double: not an exit code", args);
  if (rc == 0 && cli_flag(argc, av, "--turbidity") && !std::isfinite(d))
    die("cli_double accepted a non-finite value", args);
  int n = 777;
  rc = cli_int("fuzz", argc, av, "--samples", 0, &n);
  if (!exit_code(rc)) die("cli_int: not an exit code", args);
  rc = cli_int("fuzz", argc, av, "--size", 1, &n);
  if (!exit_code(rc)) die("cli_int (required): not an exit code", args);

  if (const char* list = cli_flag(argc, av, "--airlight")) {
    double out[4] = {0, 0, 0, 0};
    int count = -1;
    rc = cli_double_list("fuzz", "--airlight", list, out, 4, &count);
    if (!exit_code(rc)) die("cli_double_list: not an exit code", args);
    if (rc == 0) {
      if (count < 0 || count > 4) die("cli_double_list: count outside [0, capacity]", args);
      for (int k = 0; k < count; ++k)
        if (!std::isfinite(out[k])) die("cli_double_list accepted a non-finite value", args);
    }
  }

  aerial_atmosphere atm;
  rc = cli_parse_atmosphere("fuzz", argc, av, 1, &atm);
  if (!exit_code(rc)) die("cli_parse_atmosphere: not an exit code", args);
  int32_t sky_model = AERIAL_SKY_MODEL_PREETHAM;
  double albedo = 0.2;
  rc = cli_parse_sky_model("fuzz", argc, av, &sky_model, &albedo);
  if (!exit_code(rc)) die("cli_parse_sky_model: not an exit code", args);
  if (rc == 0 && sky_model != AERIAL_SKY_MODEL_PREETHAM &&
      sky_model != AERIAL_SKY_MODEL_HOSEK_WILKIE)
    die("cli_parse_sky_model: an unknown model", args);
  aerial_projection proj;
  rc = cli_parse_projection("fuzz", argc, av, 64, 48, &proj);
  if (!exit_code(rc)) die("cli_parse_projection: not an exit code", args);
  if (rc == 0 && (proj.width != 64 || proj.height != 48)) die("cli_parse_projection: size", args);
  return 0;
}
