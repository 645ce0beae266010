/* A stand-in media component for tests (AERIAL_MEDIA_MODULE=<this file>): it speaks the module
 * interface (core/io/media_api.h) and misbehaves in the one way $AERIAL_TEST_STUB names, read at
 * each call, so that libaerial's checks of everything a module returns can be seen to hold:
 *
 *   ok                 a sane module: every video has 2 frames of 4 x 4 RGB pixels; one camera
 *                      "stub-camera-0" giving 4 x 4 RGB frames
 *   null-<function>    that entry of the table is NULL (video_read, release, capture_frame, ...)
 *   version            the table says interface version 99
 *   small-table        the table's struct_size is 8 bytes
 *   long-description   the description has no NUL in its first 4096 bytes
 *   channels-1, channels-2, channels-4   frames of that many channels (buffer sized to match)
 *   zero-width         a frame 0 pixels wide
 *   huge-side          a frame 1048576 pixels wide (buffer of 3 bytes)
 *   no-pixels          a frame with a NULL buffer
 *   bgr-7              a frame whose channel order is 7
 *   no-handle          video_open succeeds but returns no handle
 *   id-no-nul          a camera id that fills its whole buffer, no NUL
 *   camera-count-huge  2,000,000,000 cameras
 *   camera-count-negative  -1 cameras
 *   error-no-nul       video_read fails with a message that fills its buffer, no NUL */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/io/media_api.h"

static const char* mode(void) {
  const char* m = getenv("AERIAL_TEST_STUB");
  return m ? m : "ok";
}

static int is(const char* m) { return strcmp(mode(), m) == 0; }

static int32_t video_open(const char* path, void** video, double* fps, int64_t* declared_frames,
                          aerial_media_error* err) {
  static int frames_left;
  (void)path;
  (void)err;
  frames_left = 2;
  *video = is("no-handle") ? NULL : &frames_left;
  *fps = 25;
  *declared_frames = 2;
  return 0;
}

static int32_t fill_frame(aerial_media_pixels* out) {
  int32_t w = 4, h = 4, c = 3, bgr = 0;
  size_t bytes;
  if (is("channels-1")) c = 1;
  if (is("channels-2")) c = 2;
  if (is("channels-4")) c = 4;
  if (is("zero-width")) w = 0;
  if (is("bgr-7")) bgr = 7;
  bytes = (size_t)(w > 0 ? w : 1) * (size_t)h * (size_t)c;
  if (is("huge-side")) {
    w = 1 << 20;
    bytes = 3;
  }
  out->data = is("no-pixels") ? NULL : (unsigned char*)calloc(bytes, 1);
  out->width = w;
  out->height = h;
  out->channels = c;
  out->bgr = bgr;
  return 0;
}

static int32_t video_read(void* video, aerial_media_pixels* out, int32_t* has_frame,
                          aerial_media_error* err) {
  int* left = (int*)video;
  if (is("error-no-nul")) {
    err->kind = 4; /* Parse */
    memset(err->message, 'e', sizeof err->message);
    return 1;
  }
  *has_frame = 0;
  if (*left <= 0) return 0;
  --*left;
  *has_frame = 1;
  return fill_frame(out);
}

static void video_close(void* video) { (void)video; }

static int32_t capture_available(void) { return 1; }

static int32_t capture_camera_count(int32_t* count, aerial_media_error* err) {
  (void)err;
  *count = is("camera-count-huge") ? 2000000000 : is("camera-count-negative") ? -1 : 1;
  return 0;
}

static int32_t capture_camera_id(int32_t index, char* buffer, size_t capacity,
                                 aerial_media_error* err) {
  (void)index;
  (void)err;
  if (is("id-no-nul")) {
    memset(buffer, 'c', capacity);
    return 0;
  }
  strncpy(buffer, "stub-camera-0", capacity - 1);
  buffer[capacity - 1] = '\0';
  return 0;
}

static int32_t capture_frame(int32_t index, int32_t timeout_ms, aerial_media_pixels* out,
                             aerial_media_error* err) {
  (void)index;
  (void)timeout_ms;
  (void)err;
  return fill_frame(out);
}

static void release(void* buffer) { free(buffer); }

static char long_description[4096];

__attribute__((visibility("default"))) const aerial_media_api* aerial_media_module(
    uint32_t version) {
  static aerial_media_api api;
  aerial_media_api a = {sizeof(aerial_media_api),
                        AERIAL_MEDIA_API_VERSION,
                        "aerial test stub media component",
                        video_open,
                        video_read,
                        video_close,
                        capture_available,
                        capture_camera_count,
                        capture_camera_id,
                        capture_frame,
                        release};
  (void)version;
  if (is("version")) a.version = 99;
  if (is("small-table")) a.struct_size = 8;
  if (is("long-description")) {
    memset(long_description, 'd', sizeof long_description);
    a.description = long_description;
  }
  if (is("null-video_open")) a.video_open = NULL;
  if (is("null-video_read")) a.video_read = NULL;
  if (is("null-video_close")) a.video_close = NULL;
  if (is("null-capture_available")) a.capture_available = NULL;
  if (is("null-capture_camera_count")) a.capture_camera_count = NULL;
  if (is("null-capture_camera_id")) a.capture_camera_id = NULL;
  if (is("null-capture_frame")) a.capture_frame = NULL;
  if (is("null-release")) a.release = NULL;
  api = a;
  return &api;
}
