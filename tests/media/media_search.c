/* The module search: libaerial looks for libaerial_media.so only in its own directory, resolved
 * to an absolute path when it loads, never relative to the working directory and never through
 * the loader's search path. Two ways in, each with a booby-trapped module
 * (tests/media/media_trap.c, whose constructor writes a marker file) where the old search would
 * have found it:
 *
 *   relative   libaerial is dlopen()ed through a relative path ("lib/libaerial.so", a symlink to
 * the build's library), then the program changes directory to one holding lib/libaerial_media.so
 * and libaerial_media.so (both traps): the first use of the component must load the real module
 * beside the real libaerial, and no trap; lonely     a copy of libaerial in a folder with no
 * module, loaded by absolute path, with LD_LIBRARY_PATH ":" (an empty entry: the working
 * directory), working directory holding a trap: no module loads at all, and the message says what
 * failed.
 *
 * Usage: media_search MODE LIBAERIAL TRAP WORKDIR [REAL_MODULE]   (exit 0 = pass) */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <link.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int g_failures = 0;

#define CHECK(cond, ...)                                         \
  do {                                                           \
    if (!(cond)) {                                               \
      ++g_failures;                                              \
      fprintf(stderr, "%s:%d: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                              \
      fputc('\n', stderr);                                       \
    }                                                            \
  } while (0)

static void die(const char* what) {
  fprintf(stderr, "setup: %s: %s\n", what, strerror(errno));
  exit(2);
}

static void copy_file(const char* from, const char* to) {
  char buf[1 << 16];
  FILE* in = fopen(from, "rb");
  FILE* out = fopen(to, "wb");
  size_t n;
  if (!in || !out) die(to);
  while ((n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, out) != n) die(to);
  fclose(in);
  if (fclose(out) != 0) die(to);
}

static void make_dir(const char* p) {
  if (mkdir(p, 0755) != 0 && errno != EEXIST) die(p);
}

struct scan {
  const char* forbidden_dir;  /* no loaded object may lie under it */
  char real_module[PATH_MAX]; /* resolved path of a loaded libaerial_media.so, "" when none */
  int forbidden_loaded;
};

static int scan_object(struct dl_phdr_info* info, size_t size, void* data) {
  struct scan* s = (struct scan*)data;
  char real[PATH_MAX];
  (void)size;
  if (!info->dlpi_name || !info->dlpi_name[0] || !realpath(info->dlpi_name, real)) return 0;
  if (strncmp(real, s->forbidden_dir, strlen(s->forbidden_dir)) == 0) {
    s->forbidden_loaded = 1;
    fprintf(stderr, "loaded from the forbidden folder: %s\n", real);
  }
  if (strstr(real, "libaerial_media.so"))
    snprintf(s->real_module, sizeof s->real_module, "%s", real);
  return 0;
}

int main(int argc, char** argv) {
  const char *mode, *lib, *trap, *work, *real_module;
  char path[PATH_MAX], marker[PATH_MAX], elsewhere[1024], avi[PATH_MAX];
  struct scan s;
  void* h;
  int32_t (*capture_available)(void);
  int (*video_open)(const void*, const char*, void**);
  const char* (*last_error)(void);
  void* video = NULL;
  int status, available;
  FILE* f;
  if (argc < 5) {
    fprintf(stderr, "usage: media_search relative|lonely LIBAERIAL TRAP WORKDIR [REAL_MODULE]\n");
    return 2;
  }
  mode = argv[1];
  lib = argv[2];
  trap = argv[3];
  work = argv[4];
  real_module = argc > 5 ? argv[5] : "";
  if (strlen(work) > 900) {
    fprintf(stderr, "setup: WORKDIR longer than 900 bytes\n");
    return 2;
  }
  make_dir(work);
  snprintf(marker, sizeof marker, "%s/trap-loaded", work);
  unlink(marker);
  setenv("AERIAL_TEST_TRAP_MARKER", marker, 1);
  unsetenv("AERIAL_MEDIA_MODULE");
  /* the traps: <work>/elsewhere/libaerial_media.so and <work>/elsewhere/lib/libaerial_media.so */
  snprintf(elsewhere, sizeof elsewhere, "%s/elsewhere", work);
  make_dir(elsewhere);
  snprintf(path, sizeof path, "%s/lib", elsewhere);
  make_dir(path);
  snprintf(path, sizeof path, "%s/lib/libaerial_media.so", elsewhere);
  copy_file(trap, path);
  snprintf(path, sizeof path, "%s/libaerial_media.so", elsewhere);
  copy_file(trap, path);
  snprintf(avi, sizeof avi, "%s/clip.avi", elsewhere);
  f = fopen(avi, "wb");
  if (!f) die(avi);
  fputs("not a video", f);
  fclose(f);

  if (chdir(work) != 0) die(work);
  if (strcmp(mode, "relative") == 0) {
    make_dir("lib");
    unlink("lib/libaerial.so");
    if (symlink(lib, "lib/libaerial.so") != 0) die("lib/libaerial.so");
    h = dlopen("lib/libaerial.so", RTLD_NOW | RTLD_LOCAL);
  } else {
    snprintf(path, sizeof path, "%s/lonely", work);
    make_dir(path);
    snprintf(path, sizeof path, "%s/lonely/libaerial.so", work);
    copy_file(lib, path);
    h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  }
  if (!h) {
    fprintf(stderr, "setup: dlopen libaerial: %s\n", dlerror());
    return 2;
  }
  *(void**)&capture_available = dlsym(h, "aerial_capture_available");
  *(void**)&video_open = dlsym(h, "aerial_video_open");
  *(void**)&last_error = dlsym(h, "aerial_last_error");
  if (!capture_available || !video_open || !last_error) {
    fprintf(stderr, "setup: libaerial lacks its symbols\n");
    return 2;
  }
  if (chdir(elsewhere) != 0) die(elsewhere);

  /* first use of the component: capture, then a video file */
  available = capture_available();
  status = video_open(NULL, "clip.avi", &video);
  printf("%s: capture_available %d; aerial_video_open -> %d: %s\n", mode, available, status,
         last_error());

  CHECK(access(marker, F_OK) != 0, "a libaerial_media.so from the working directory was loaded");
  memset(&s, 0, sizeof s);
  s.forbidden_dir = elsewhere;
  dl_iterate_phdr(scan_object, &s);
  CHECK(!s.forbidden_loaded, "an object under %s is loaded", elsewhere);
  if (strcmp(mode, "relative") == 0 && real_module[0]) {
    char want[PATH_MAX];
    if (!realpath(real_module, want)) die(real_module);
    CHECK(strcmp(s.real_module, want) == 0, "loaded module '%s', expected '%s'", s.real_module,
          want);
    /* the real component loaded: the file is opened and found not to be a video */
    CHECK(status != 0 && strstr(last_error(), "media component") == NULL,
          "the video call reached the module: %s", last_error());
  } else if (strcmp(mode, "lonely") == 0) {
    CHECK(s.real_module[0] == '\0', "a module loaded: %s", s.real_module);
    CHECK(strstr(last_error(), "media component") != NULL && strstr(last_error(), "lonely") != NULL,
          "the message names the component and the folder searched: %s", last_error());
  }
  if (g_failures) fprintf(stderr, "%d check(s) failed\n", g_failures);
  return g_failures ? 1 : 0;
}
