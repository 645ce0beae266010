/* The media component's interface (libaerial_media.so: it keeps the core lean).
 * libaerial loads the module on first use (core/io/media.cpp) and calls its one exported symbol,
 * aerial_media_module(AERIAL_MEDIA_API_VERSION), which returns this table, or NULL when the module
 * speaks another version. Only C types cross the boundary: a call returns 0 on success; otherwise
 * it fills err (kind: an aerial::ErrorKind value, message: NUL-terminated) and returns non-zero.
 * Buffers the module returns (pixels) are released with api->release.
 * The version changes whenever a function's signature or the table's layout does: version 2 gave
 * image_encode its aerial_media_encode_options (the PNG zlib level, the JPEG quality); version 3
 * removed image_decode and image_encode (PNG and JPEG are the core's own, core/io/png_decode.hpp,
 * core/io/jpeg_codec.hpp): the module holds video files and camera capture only. */
#ifndef AERIAL_MEDIA_API_H
#define AERIAL_MEDIA_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define AERIAL_MEDIA_API_VERSION 3u
#define AERIAL_MEDIA_ENTRY "aerial_media_module"

typedef struct aerial_media_error {
  int32_t kind; /* aerial::ErrorKind */
  char message[1024];
} aerial_media_error;

/* 8-bit pixels, rows packed (stride = width * channels), from malloc in the module. */
typedef struct aerial_media_pixels {
  unsigned char* data;
  int32_t width;
  int32_t height;
  int32_t channels; /* 3 */
  int32_t bgr;      /* 1: B, G, R byte order (libcamera RGB888); 0: R, G, B(, A) */
} aerial_media_pixels;

typedef struct aerial_media_api {
  uint32_t struct_size;
  uint32_t version; /* AERIAL_MEDIA_API_VERSION */
  const char* description;
  /* A video file (FFmpeg). fps: 0 when unknown; declared_frames: the container's count, 0 when
   * unknown. */
  int32_t (*video_open)(const char* path, void** video, double* fps, int64_t* declared_frames,
                        aerial_media_error* err);
  /* The next frame as RGB8; *has_frame = 0 at the end. */
  int32_t (*video_read)(void* video, aerial_media_pixels* out, int32_t* has_frame,
                        aerial_media_error* err);
  void (*video_close)(void* video);
  /* Camera capture (libcamera): capture_available is 0 when the module was built without it. */
  int32_t (*capture_available)(void);
  int32_t (*capture_camera_count)(int32_t* count, aerial_media_error* err);
  int32_t (*capture_camera_id)(int32_t index, char* buffer, size_t capacity,
                               aerial_media_error* err);
  int32_t (*capture_frame)(int32_t index, int32_t timeout_ms, aerial_media_pixels* out,
                           aerial_media_error* err);
  void (*release)(void* buffer);
} aerial_media_api;

typedef const aerial_media_api* (*aerial_media_entry_fn)(uint32_t version);

#ifdef __cplusplus
}
#endif

#endif
