/* libaerial without its media component (a lean core). Run with
 * AERIAL_MEDIA_MODULE=/nonexistent/libaerial_media.so (tests/CMakeLists.txt), which makes libaerial
 * load that file only: every call that needs the component (video files, capture) returns
 * AERIAL_ERROR_UNSUPPORTED with a message naming it, and PNG, JPEG and EXR files, which the core
 * reads and writes itself, still work. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerial/aerial.h"

static int g_failures = 0;

#define EXPECT_UNSUPPORTED(call)                                                               \
  do {                                                                                         \
    aerial_status s_ = (call);                                                                 \
    const char* m_ = aerial_last_error();                                                      \
    printf("%s -> %s: %s\n", #call, aerial_status_name(s_), m_);                               \
    if (s_ != AERIAL_ERROR_UNSUPPORTED || strstr(m_, "media component") == NULL ||             \
        strstr(m_, "libaerial_media.so") == NULL) {                                            \
      ++g_failures;                                                                            \
      fprintf(stderr, "%s:%d: expected AERIAL_ERROR_UNSUPPORTED naming the media component\n", \
              __FILE__, __LINE__);                                                             \
    }                                                                                          \
  } while (0)

#define CHECK_OK(call)                                                                             \
  do {                                                                                             \
    aerial_status s_ = (call);                                                                     \
    if (s_ != AERIAL_OK) {                                                                         \
      ++g_failures;                                                                                \
      fprintf(stderr, "%s:%d: %s -> %s '%s'\n", __FILE__, __LINE__, #call, aerial_status_name(s_), \
              aerial_last_error());                                                                \
    }                                                                                              \
  } while (0)

/* A 1x1 RGBA PNG (one pixel, 0, 0, 0, 0). */
static const unsigned char k_png[] = {
    0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A, 0x00, 0x00, 0x00, 0x0D, 0x49, 0x48,
    0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00,
    0x00, 0x1F, 0x15, 0xC4, 0x89, 0x00, 0x00, 0x00, 0x0A, 0x49, 0x44, 0x41, 0x54, 0x78,
    0x9C, 0x63, 0x00, 0x01, 0x00, 0x00, 0x05, 0x00, 0x01, 0x0D, 0x0A, 0x2D, 0xB4, 0x00,
    0x00, 0x00, 0x00, 0x49, 0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82};

static int write_file(const char* path, const unsigned char* b, size_t n) {
  FILE* f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(b, 1, n, f);
  return fclose(f) == 0;
}

int main(int argc, char** argv) {
  const char* dir = argc > 1 ? argv[1] : ".";
  char png[4096], jpg[4096], exr[4096], avi[4096], seq[4096];
  aerial_image_view img, back;
  int64_t count = -1;
  char id[64];
  aerial_image *owner = NULL, *loaded = NULL;
  aerial_video* video = NULL;
  snprintf(png, sizeof png, "%s/media_absent.png", dir);
  snprintf(jpg, sizeof jpg, "%s/media_absent.jpg", dir);
  snprintf(exr, sizeof exr, "%s/media_absent.exr", dir);
  snprintf(avi, sizeof avi, "%s/media_absent.avi", dir);
  snprintf(seq, sizeof seq, "%s/media_absent*.exr", dir);
  if (!write_file(png, k_png, sizeof k_png) || !write_file(avi, k_png, sizeof k_png)) {
    fprintf(stderr, "cannot write test files in %s\n", dir);
    return 1;
  }

  memset(&img, 0, sizeof img);
  memset(&back, 0, sizeof back);
  /* PNG and JPEG are the core's own: a load, then a save and a load back of each. */
  CHECK_OK(aerial_image_load(NULL, png, &loaded));
  if (loaded) CHECK_OK(aerial_image_borrow(loaded, &back));
  if (back.width != 1 || back.height != 1 || back.format != AERIAL_PIXEL_FORMAT_RGBA8) {
    ++g_failures;
    fprintf(stderr, "PNG load: %dx%d format %d, expected 1x1 RGBA8\n", (int)back.width,
            (int)back.height, (int)back.format);
  }
  aerial_image_destroy(loaded);
  loaded = NULL;
  CHECK_OK(aerial_image_create(4, 3, AERIAL_PIXEL_FORMAT_RGB32F, AERIAL_TRANSFER_FUNCTION_LINEAR,
                               &owner));
  CHECK_OK(aerial_image_borrow(owner, &img));
  ((float*)img.data)[0] = 0.25f;
  {
    const char* files[2];
    int i;
    files[0] = png;
    files[1] = jpg;
    for (i = 0; i < 2; ++i) {
      memset(&back, 0, sizeof back);
      CHECK_OK(aerial_image_save(files[i], &img, NULL));
      CHECK_OK(aerial_image_load(NULL, files[i], &loaded));
      if (loaded) CHECK_OK(aerial_image_borrow(loaded, &back));
      if (back.width != 4 || back.height != 3 || back.format != AERIAL_PIXEL_FORMAT_RGB8) {
        ++g_failures;
        fprintf(stderr, "%s round trip: %dx%d format %d\n", files[i], (int)back.width,
                (int)back.height, (int)back.format);
      } else {
        printf("%s round trip without the media component: ok\n", files[i]);
      }
      aerial_image_destroy(loaded);
      loaded = NULL;
    }
  }
  EXPECT_UNSUPPORTED(aerial_video_open(NULL, avi, &video));
  if (video) ++g_failures;
  if (aerial_capture_available() != 0) {
    ++g_failures;
    fprintf(stderr, "aerial_capture_available() = 1 without the media component\n");
  }
  EXPECT_UNSUPPORTED(aerial_capture_camera_count(&count));
  EXPECT_UNSUPPORTED(aerial_capture_camera_id(0, id, (int32_t)sizeof id));
  EXPECT_UNSUPPORTED(aerial_capture_frame(0, 100, &loaded));
  if (loaded) ++g_failures;

  /* EXR is the core's own: save, load, and an EXR image sequence through aerial_video_*. */
  CHECK_OK(aerial_image_save(exr, &img, NULL));
  CHECK_OK(aerial_image_load(NULL, exr, &loaded));
  if (loaded) CHECK_OK(aerial_image_borrow(loaded, &back));
  if (back.width != 4 || back.height != 3 || !back.data || ((float*)back.data)[0] != 0.25f) {
    ++g_failures;
    fprintf(stderr, "EXR round trip: %dx%d, first value wrong\n", (int)back.width,
            (int)back.height);
  } else {
    printf("EXR round trip without the media component: ok\n");
  }
  aerial_image_destroy(loaded);
  loaded = NULL;
  CHECK_OK(aerial_video_open(NULL, seq, &video));
  if (video) {
    int32_t has = 0;
    CHECK_OK(aerial_video_read(video, &loaded, &has));
    if (!has || !loaded) ++g_failures;
    aerial_image_destroy(loaded);
    aerial_video_destroy(video);
  }
  aerial_image_destroy(owner);
  remove(png);
  remove(jpg);
  remove(exr);
  remove(avi);
  printf("%s\n", g_failures ? "FAILED" : "all checks passed");
  return g_failures ? 1 : 0;
}
