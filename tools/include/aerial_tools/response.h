/* aerial tools: a camera's response from an exposure bracket, and the bracket's merge into a
 * linear HDR image. A small C library beside libaerial (docs/architecture.md "Tools library"): the
 * aerial CLI links it for calibrate-response and merge-hdr; the lean core does not (it links
 * OpenCV's photo module for the known-exposure-time methods).
 *
 * Frames are 8-bit display-referred RGB of one moment at several exposures, all the same size.
 * A code is "usable" in a frame when dark_code <= code <= clip_code: below is near-black (noise,
 * the black border of a fisheye), above is clipped or on the sensor's shoulder.
 *
 * The inverse response is tabulated: inverse[c][k] is the relative linear radiance of code k in
 * channel c (k = 0..255), monotone non-decreasing, 1 at k = 255. Exposures are relative, the
 * longest usable frame's = 1.
 *
 * Every function returns 0 on success, 2 for bad input (message names the argument and value),
 * 3 when the data cannot give an answer (too few usable pixels), 1 for other failures; message
 * (capacity bytes, may be NULL) gets one line. */
#ifndef AERIAL_TOOLS_RESPONSE_H
#define AERIAL_TOOLS_RESPONSE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define AERIAL_TOOLS_RESPONSE_CODES 256
#define AERIAL_TOOLS_MAX_FRAMES 64

#define AERIAL_TOOLS_OK 0
#define AERIAL_TOOLS_ERROR_FAILURE 1
#define AERIAL_TOOLS_ERROR_INVALID_ARGUMENT 2
#define AERIAL_TOOLS_ERROR_NO_DATA 3

typedef struct aerial_tools_frame {
  const uint8_t* data; /* R, G, B(, A) bytes */
  int32_t width;
  int32_t height;
  int64_t stride_bytes;
  int32_t channels; /* 3 (RGB) or 4 (RGBA; A ignored) */
} aerial_tools_frame;

typedef enum aerial_tools_response_method {
  /* Unknown exposure ratios: Mitsunaga & Nayar 1999, a polynomial inverse response and the ratios
     re-estimated in turn. A bracket fixes the response only up to an exponent (f and f^g with
     ratios R^g fit the same frames: Grossberg & Nayar 2003); reference_gamma fixes it. */
  AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR = 0,
  /* Known exposure times (OpenCV photo): Debevec & Malik 1997, Robertson et al. 2003. */
  AERIAL_TOOLS_RESPONSE_DEBEVEC = 1,
  AERIAL_TOOLS_RESPONSE_ROBERTSON = 2
} aerial_tools_response_method;

typedef struct aerial_tools_response_options {
  uint32_t struct_size;
  int32_t method;    /* aerial_tools_response_method. Default MITSUNAGA_NAYAR */
  int32_t dark_code; /* usable codes start here. Default 10 */
  int32_t clip_code; /* and end here. Default 245 */
  int32_t degree; /* Mitsunaga–Nayar polynomial degree, [2, 10], or 0: the degree in [2, 7] whose
                     fit has the smallest residual_log_rms (Mitsunaga and Nayar's order choice).
                     Default 0 */
  int64_t sample_count; /* pixels sampled for Mitsunaga–Nayar, [100, 10^6]. Default 4000 */
  uint64_t seed;        /* of the pixel sampling. Default 1 */
  /* Mitsunaga–Nayar: the exponent no bracket determines is set so that the inverse response's
     log-log slope over codes 0.1–0.9 (least squares) is this. Default 2.2 (PNG gAMA 0.45455,
     the mid-tones of sRGB). */
  double reference_gamma;
  const double* exposure_times_s; /* count positive times (DEBEVEC, ROBERTSON), else NULL */
  const uint8_t* mask; /* width × height bytes, 0 = not sky (not sampled, not counted); NULL: all */
  /* Mitsunaga–Nayar: a frame with fewer samples usable in all channels is left out. Default 20 */
  int64_t min_frame_samples;
} aerial_tools_response_options;

void aerial_tools_response_options_defaults(aerial_tools_response_options* options);

/* How constant the exposure ratio is across the frame once linearised, for two frames adjacent
 * in exposure (tools/src/pair_consistency.hpp): over the pixels usable in both (all channels, in
 * the mask), ratio is the median pixel-wise ratio of the linearised codes (longer / shorter);
 * spread is 1.4826 × MAD(ln r) / |median ln r| (the same for every exponent of the response);
 * spread_srgb the same with the sRGB decode instead of the recovered response. */
typedef struct aerial_tools_pair {
  int64_t shorter; /* frame index */
  int64_t longer;
  int64_t pixels;
  double ratio;
  double spread;
  double spread_srgb;
} aerial_tools_pair;

typedef struct aerial_tools_response_result {
  uint32_t struct_size;
  double inverse[3][AERIAL_TOOLS_RESPONSE_CODES];
  int64_t frames_used;
  int64_t iterations;      /* Mitsunaga–Nayar alternations until the ratios stopped moving */
  double residual_log_rms; /* RMS of ln(f(M_i)/e_i) − ln(f(M_j)/e_j) over the pairs used */
  double exponent; /* Mitsunaga–Nayar: the exponent applied for reference_gamma (1 else) */
  int32_t degree;  /* Mitsunaga–Nayar: the polynomial degree used (0 else) */
  /* The pairs of used frames adjacent in exposure sharing at least min_frame_samples usable
     pixels, shortest first. */
  int64_t pair_count;
  aerial_tools_pair pairs[AERIAL_TOOLS_MAX_FRAMES - 1];
} aerial_tools_response_result;

/* Per frame (arrays of count, any may be NULL): exposure (relative; NaN for a frame left out),
 * usable_fraction (of the mask's pixels, all channels usable) and saturated_fraction (any channel
 * above clip_code). */
int32_t aerial_tools_response_calibrate(const aerial_tools_frame* frames, int64_t count,
                                        const aerial_tools_response_options* options,
                                        aerial_tools_response_result* result, double* exposure,
                                        double* usable_fraction, double* saturated_fraction,
                                        char* message, size_t capacity);

/* For a bracket, its inverse response and exposures (NaN: a frame left out): the adjacent pairs'
 * consistency (pairs: capacity AERIAL_TOOLS_MAX_FRAMES - 1, *pair_count set; pairs sharing fewer
 * than min_pixels usable pixels are not listed) and per frame (arrays of count, may be NULL) the
 * usable and saturated fractions of the mask's pixels (mask NULL: all), as
 * aerial_tools_response_calibrate reports them. */
int32_t aerial_tools_bracket_report(const aerial_tools_frame* frames, int64_t count,
                                    const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES],
                                    const double* exposure, int32_t dark_code, int32_t clip_code,
                                    const uint8_t* mask, int64_t min_pixels,
                                    aerial_tools_pair* pairs, int64_t* pair_count,
                                    double* usable_fraction, double* saturated_fraction,
                                    char* message, size_t capacity);

/* The exposures of frames given their inverse response (Mitsunaga–Nayar's ratio step alone):
 * exposure[count] as above. */
int32_t aerial_tools_exposure_estimate(const aerial_tools_frame* frames, int64_t count,
                                       const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES],
                                       const aerial_tools_response_options* options,
                                       double* exposure, char* message, size_t capacity);

/* The weighted merge: out (width × height × 3 floats, rows packed) = Σ w(M) f(M)/e / Σ w(M) per
 * channel, w a hat over [dark_code, clip_code] (0 outside: clipped and near-black codes do not
 * count). A pixel no frame measured is NaN; *unmeasured (may be NULL) counts such pixel channels.
 * Frames with a NaN exposure are skipped. */
int32_t aerial_tools_hdr_merge(const aerial_tools_frame* frames, int64_t count,
                               const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES],
                               const double* exposure, int32_t dark_code, int32_t clip_code,
                               float* out, int64_t* unmeasured, char* message, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
