/* clang-format off */
/*
 * aerial — turbidity-based aerial perspective for outdoor mixed reality.
 *
 * The only public header of libaerial. C99, no dependencies beyond <stddef.h> and <stdint.h>.
 * Equation numbers (Eq. N) refer to Morales, Oishi, Ikeuchi, "Turbidity-based Aerial Perspective
 * Rendering for Mixed Reality", IPSJ CVIM 2014.
 *
 * Conventions (docs/conventions.md states them in full)
 *  - Names: functions are aerial_<object>_<verb> (aerial_<object>_<property> for a pure accessor),
 *    conversions aerial_<to>_from_<from>; every handle is released by aerial_<object>_destroy (NULL
 *    allowed; AERIAL_OK, or AERIAL_ERROR_BUSY for a context, tracker or video that a call on
 *    another thread uses, which then stays as it is); every enum aerial_E has aerial_E_name (NULL for an unknown value)
 *    and aerial_E_from_name (AERIAL_ERROR_NOT_FOUND for an unknown name); its constants are
 *    AERIAL_<E>_<VALUE>. Counts (of pixels, samples, distances, …) and indices into them are int64_t.
 *  - Every function returns aerial_status (AERIAL_OK = 0) unless it is a pure query (version, names);
 *    results come back through out-pointers, which are left untouched on failure unless stated.
 *  - Error message: every aerial_* call except aerial_last_error and the pure name/version queries
 *    clears the calling thread's message on entry; a failing call sets it (naming the argument and
 *    its value). A successful call sets it only to describe a warning it also reports in a result
 *    flag: aerial_turbidity_estimate and aerial_turbidity_estimate_samples with
 *    AERIAL_ESTIMATE_NO_STRUCTURE; aerial_render_remove and aerial_render_transfer with
 *    aerial_render_report.pixels_overflowed > 0. The pointer stays valid until the thread's next aerial_* call.
 *  - Units are in names: _m metres, _nm nanometres, _rad radians, _deg degrees, _per_m per metre,
 *    _s seconds. Zenith angle θ is measured from straight up; azimuth φ clockwise from north
 *    (east = π/2), as in solar-position practice.
 *  - Options, descriptor and result structs start with `uint32_t struct_size`; fill them with the
 *    matching aerial_*_defaults() call, then change fields. A smaller struct_size (a program built
 *    against an older header) is accepted down to the struct's 1.0 size: input fields beyond it read
 *    as their defaults, output fields beyond it are not written. A larger one (a newer header) is
 *    refused with AERIAL_ERROR_INVALID_ARGUMENT and nothing is written. No struct holds another
 *    struct with a struct_size by value.
 *  - Booleans are int32_t (0 = false). Strings are UTF-8. Caller-owned output buffers come with a
 *    capacity that is checked.
 *  - Thread safety: a configured aerial_context is read-only during computation and all compute
 *    calls on one context may run concurrently. A call documented "changes the context" run while
 *    another call uses that context (or a compute call while one changes it) returns
 *    AERIAL_ERROR_BUSY instead. A tracker or video is used by one thread at a time: a second call on
 *    it while one runs returns AERIAL_ERROR_BUSY. Functions without a handle are thread-safe.
 */
#ifndef AERIAL_AERIAL_H
#define AERIAL_AERIAL_H

#include <stddef.h>
#include <stdint.h>

#include "aerial/version.h" /* generated: AERIAL_VERSION_MAJOR/MINOR/PATCH, AERIAL_ABI_VERSION */
#include "aerial/constants.h" /* the numeric constants (bounds, defaults, flags): one definition,
                                  used by the library's core too */

#if defined(_WIN32)
#if defined(AERIAL_BUILDING_LIBRARY)
#define AERIAL_API __declspec(dllexport)
#else
#define AERIAL_API __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define AERIAL_API __attribute__((visibility("default")))
#else
#define AERIAL_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------- */
/* Status, errors, version                                                                        */
/* ---------------------------------------------------------------------------------------------- */

typedef enum aerial_status {
  AERIAL_OK = 0,
  AERIAL_ERROR_INVALID_ARGUMENT = 1,  /* NULL where not allowed, NaN/inf, wrong size or enum value */
  AERIAL_ERROR_OUT_OF_DOMAIN = 2,     /* finite but outside the model's domain (T < 1, sun below horizon) */
  AERIAL_ERROR_BUFFER_TOO_SMALL = 3,  /* a caller buffer's capacity is below what is needed */
  AERIAL_ERROR_IO = 4,                /* a file could not be opened, read or written */
  AERIAL_ERROR_PARSE = 5,             /* a file or string was read but is malformed */
  AERIAL_ERROR_NOT_FOUND = 6,         /* unknown name (camera, model, layout) */
  AERIAL_ERROR_NO_DATA = 7,           /* not enough usable input (no sky pixels, empty mask) */
  AERIAL_ERROR_NOT_CONVERGED = 8,     /* a solver gave up; the result's fields say how far it got */
  AERIAL_ERROR_UNSUPPORTED = 9,       /* a component absent (media, libcamera) or a format not handled */
  AERIAL_ERROR_OUT_OF_MEMORY = 10,    /* an allocation failed (decode buffer, LUT, OpenCV, the media
                                         component): never reported as IO or PARSE */
  AERIAL_ERROR_INTERNAL = 11,         /* a bug: please report the message */
  AERIAL_ERROR_BUSY = 12              /* a tracker or video used from a second thread while a call on
                                         it runs, or a context changed while in use (or used while
                                         being changed): nothing was done; retry or serialise */
} aerial_status;

/* Name of a status ("AERIAL_ERROR_INVALID_ARGUMENT"); NULL for an unknown value. */
AERIAL_API const char* aerial_status_name(int32_t status);
/* Parse a status name ("AERIAL_OK", "AERIAL_ERROR_BUSY", …) into *status. */
AERIAL_API aerial_status aerial_status_from_name(const char* name, int32_t* status);

/* Message of the last failed call on this thread ("" if none). Valid until the next aerial_* call
 * on this thread. */
AERIAL_API const char* aerial_last_error(void);

/* AERIAL_ABI_VERSION of the loaded library; compare with the header's macro. */
AERIAL_API uint32_t aerial_abi_version(void);

/* "MAJOR.MINOR.PATCH" of the loaded library. */
AERIAL_API const char* aerial_version_string(void);

/* AERIAL_VERSION_NUMBER of the loaded library: MAJOR·10000 + MINOR·100 + PATCH (10000 for 1.0.0).
 * Compare with AERIAL_VERSION_AT_LEAST(major, minor, patch) at compile time. */
AERIAL_API uint32_t aerial_version_number(void);

/* ---------------------------------------------------------------------------------------------- */
/* Atmosphere: scattering (docs/equations.md §1, Eq. 3–5, 10–14)                                               */
/* ---------------------------------------------------------------------------------------------- */

typedef enum aerial_scattering_model {
  AERIAL_SCATTERING_MODEL_MORALES2014 = 0,  /* the paper's corrected model (K_R, K_M = 0.0092), default */
  AERIAL_SCATTERING_MODEL_ZHAO = 1,         /* c(T) = (0.6544T − 0.6510)e-18, Preetham's K(λ), no K_R */
  AERIAL_SCATTERING_MODEL_PREETHAM1999 = 2  /* c(T) as printed by Preetham: (0.6544T − 0.6510)e-16 */
} aerial_scattering_model;

/* Parse "morales2014" | "zhao" | "preetham1999" into *model (AERIAL_ERROR_NOT_FOUND otherwise). */
AERIAL_API aerial_status aerial_scattering_model_from_name(const char* name, int32_t* model);
/* Canonical name of a model, or NULL for an unknown value. */
AERIAL_API const char* aerial_scattering_model_name(int32_t model);

typedef struct aerial_atmosphere {
  uint32_t struct_size;
  double turbidity;          /* T ≥ 1 (T = 1: pure Rayleigh). Default 2.0 */
  double observer_height_m;  /* h0 above sea level, [-500, 20000]. Default 0 */
  int32_t scattering_model;  /* aerial_scattering_model. Default AERIAL_SCATTERING_MODEL_MORALES2014 */
} aerial_atmosphere;

AERIAL_API aerial_status aerial_atmosphere_defaults(aerial_atmosphere* atmosphere);

/* β_R and β_M (per metre) at one wavelength (nm, [300, 1000]) at the observer height. */
AERIAL_API aerial_status aerial_atmosphere_scattering_coefficients(
    const aerial_atmosphere* atmosphere, double wavelength_nm, double* beta_rayleigh_per_m,
    double* beta_mie_per_m);

/* Meteorological visibility (Koschmieder, 2 % contrast) V = 3.912 / β_sc(550 nm), in metres. */
AERIAL_API aerial_status aerial_visibility_from_turbidity(const aerial_atmosphere* atmosphere,
                                                          double* visibility_m);

/* Inverse of aerial_visibility_from_turbidity: the T whose visibility at the atmosphere's height and
 * model is visibility_m (atmosphere->turbidity is ignored). OUT_OF_DOMAIN when visibility_m exceeds
 * the pure-Rayleigh visibility (T = 1). */
AERIAL_API aerial_status aerial_turbidity_from_visibility(const aerial_atmosphere* atmosphere,
                                                          double visibility_m, double* turbidity);

typedef enum aerial_weather_class {
  AERIAL_WEATHER_CLASS_EXCEPTIONALLY_CLEAR = 0, /* β_M(550) ≤ 0.0639 km⁻¹ (McCartney, paper Table 3) */
  AERIAL_WEATHER_CLASS_VERY_CLEAR = 1,    /* ≤ 0.1819 */
  AERIAL_WEATHER_CLASS_CLEAR = 2,         /* ≤ 0.3769 */
  AERIAL_WEATHER_CLASS_LIGHT_HAZE = 3,    /* ≤ 0.9399 */
  AERIAL_WEATHER_CLASS_HAZE = 4,          /* ≤ 1.9459 */
  AERIAL_WEATHER_CLASS_FOG = 5           /* > 1.9459 */
} aerial_weather_class;

/* McCartney weather class of the atmosphere from its β_M at 550 nm. */
AERIAL_API aerial_status aerial_atmosphere_weather_class(const aerial_atmosphere* atmosphere,
                                                         int32_t* weather_class);
/* "exceptionally clear", "very clear", "clear", "light haze", "haze", "fog"; NULL if unknown. */
AERIAL_API const char* aerial_weather_class_name(int32_t weather_class);
/* Parse one of those names into *weather_class. */
AERIAL_API aerial_status aerial_weather_class_from_name(const char* name, int32_t* weather_class);

/* ---------------------------------------------------------------------------------------------- */
/* Sky model: Perez distribution and Preetham sky (docs/equations.md §2, Eq. 6)                                */
/* ---------------------------------------------------------------------------------------------- */

typedef struct aerial_direction {
  double zenith_rad;   /* θ from straight up, [0, π] */
  double azimuth_rad;  /* φ clockwise from north, any finite value (taken modulo 2π) */
} aerial_direction;

/* Domain of the Preetham fit used here: T ∈ [AERIAL_SKY_TURBIDITY_MIN, AERIAL_SKY_TURBIDITY_MAX]
 * (below 1.7 the Perez luminance F turns negative at the zenith; see core/sky/perez.hpp),
 * view and sun above the horizon (θ < π/2). Outside it calls return AERIAL_ERROR_OUT_OF_DOMAIN.
 * AERIAL_SKY_TURBIDITY_MIN (1.7) and _MAX (25.0) are defined in aerial/constants.h. */

/* Relative luminance Y(view)/Y(reference) = F(θ,γ)/F(θ_ref,γ_ref) (Eq. 6 and 9: Y_z cancels). */
AERIAL_API aerial_status aerial_sky_luminance_ratio(double turbidity, aerial_direction sun,
                                                    aerial_direction view,
                                                    aerial_direction reference, double* ratio);

/* Preetham sky colour in a view direction: CIE x, y and luminance Y in cd/m² (xyY[3]). */
AERIAL_API aerial_status aerial_sky_xyY(double turbidity, aerial_direction sun,
                                        aerial_direction view, double xyY[3]);

/* Zenith chromaticity and luminance (x_z, y_z, Y_z in cd/m²) for a sun zenith angle. */
AERIAL_API aerial_status aerial_sky_zenith_xyY(double turbidity, double sun_zenith_rad,
                                               double xyY[3]);

/* Sky models (docs/sky_models.md). Their turbidities are different quantities: Γ (Eq. 17) is
 * defined through Preetham's T, so every estimate reports both its model's `turbidity` and the
 * `attenuation_turbidity` that drives Γ, LUTs and apply (equal for Preetham). */
typedef enum aerial_sky_model {
  AERIAL_SKY_MODEL_PREETHAM = 0,     /* Preetham et al. 1999 with the Perez distribution (the
                                        paper's; the default) */
  AERIAL_SKY_MODEL_HOSEK_WILKIE = 1  /* Hosek & Wilkie 2012, CIE XYZ (docs/equations.md §6) */
} aerial_sky_model;

/* Hosek–Wilkie domain: T ∈ [AERIAL_HOSEK_TURBIDITY_MIN, AERIAL_HOSEK_TURBIDITY_MAX], ground albedo
 * ∈ [0, 1], sun elevation ∈ [0, π/2]. Outside it calls return AERIAL_ERROR_OUT_OF_DOMAIN.
 * AERIAL_HOSEK_TURBIDITY_MIN (1.0), _MAX (10.0) and AERIAL_DEFAULT_GROUND_ALBEDO (0.2) are defined
 * in aerial/constants.h. */

/* "preetham" or "hosek-wilkie"; NULL for an unknown value. */
AERIAL_API const char* aerial_sky_model_name(int32_t sky_model);
/* Parse "preetham" | "hosek-wilkie" into *sky_model. */
AERIAL_API aerial_status aerial_sky_model_from_name(const char* name, int32_t* sky_model);

/* Hosek–Wilkie radiance F·L_M of the X, Y, Z channels (xyz[3]; Y·683 is cd/m²) at view zenith θ and
 * angle γ to the sun, for a sun elevation η (taken as plain numbers: docs/equations.md §6's check values). */
AERIAL_API aerial_status aerial_sky_hosek_wilkie_xyz(double turbidity, double ground_albedo,
                                                     double sun_elevation_rad,
                                                     double view_zenith_rad, double gamma_rad,
                                                     double xyz[3]);

/* The Preetham turbidity of a Hosek–Wilkie sky: the Preetham T whose luminance distribution best
 * matches it (the estimator's log-luminance fit over an even spread of directions; see
 * core/estimate/attenuation_turbidity.hpp). A Hosek–Wilkie estimate's attenuation_turbidity is this
 * of its own T at its final sun. */
AERIAL_API aerial_status aerial_attenuation_turbidity_from_hosek_wilkie(
    double turbidity, double ground_albedo, double sun_zenith_rad, double* attenuation_turbidity);

/* ---------------------------------------------------------------------------------------------- */
/* Context: spectral integration grid and camera sensitivity                                      */
/* ---------------------------------------------------------------------------------------------- */

typedef struct aerial_context aerial_context;

typedef struct aerial_context_options {
  uint32_t struct_size;
  double wavelength_step_nm;  /* integration step over 380–780 nm, in [0.01, 400]; must divide
                                 400. Default 5 */
  int32_t thread_count;       /* worker threads for image kernels; 0 = all cores. Default 0 */
  /* --- appended after the first two fields (a shorter struct_size reads as the default) --- */
  int64_t max_image_pixels;   /* pixel limit of the decoders (aerial_image_load, the frames of
                                 aerial_video_open): in [1, 2^32], 0 = the default
                                 AERIAL_DEFAULT_MAX_IMAGE_PIXELS (aerial/constants.h) = 2^27 =
                                 134217728: a 16384×8192 equirectangular frame fits, its RGBA float
                                 decode stays ≤ 2 GiB, and a small file claiming 20000×20000 pixels
                                 is refused at once. Default 2^27 */
} aerial_context_options;

AERIAL_API aerial_status aerial_context_options_defaults(aerial_context_options* options);

/* Create a context with the default camera ("srgb"). options may be NULL (defaults). */
AERIAL_API aerial_status aerial_context_create(const aerial_context_options* options,
                                               aerial_context** context);
/* The context's decoder pixel limit (aerial_context_options.max_image_pixels, the default resolved). */
AERIAL_API aerial_status aerial_context_max_image_pixels(const aerial_context* context,
                                                         int64_t* max_image_pixels);
/* Destroy a context; NULL is allowed (AERIAL_OK). While another thread's call uses the context,
 * AERIAL_ERROR_BUSY and the context is not destroyed (destroy it once those calls returned). */
AERIAL_API aerial_status aerial_context_destroy(aerial_context* context);

/* Select a built-in camera sensitivity by name (see aerial_camera_info). Changes the context
 * (AERIAL_ERROR_BUSY while another call uses it). */
AERIAL_API aerial_status aerial_context_set_camera(aerial_context* context, const char* name);

/* Use caller sensitivities: count samples of wavelength_nm (strictly increasing, within [300, 1000])
 * and rgb (count×3, interleaved r,g,b, finite, ≥ 0, each channel with a positive integral over
 * 380–780 nm). They are linearly interpolated onto the grid and taken as 0 outside their range. Only
 * each channel's shape matters (Γ_c is normalised): any finite scale, up to DBL_MAX, gives the same
 * Γ. label may be NULL. Changes the context. */
AERIAL_API aerial_status aerial_context_set_camera_sensitivity(aerial_context* context,
                                                               const double* wavelength_nm,
                                                               const double* rgb, int64_t count,
                                                               const char* label);

/* Load sensitivities from a CSV file: header "wavelength_nm,r,g,b" (any case), '#' comment lines; a
 * UTF-8 byte-order mark (EF BB BF) at the start of the file is skipped. Cells are decimal numbers
 * within double's range (subnormals are finite numbers; beyond ±1.8e308 is AERIAL_ERROR_PARSE
 * naming the cell). Changes the context. */
AERIAL_API aerial_status aerial_context_load_camera_csv(aerial_context* context, const char* path);

/* Name of the context's camera (built-in name, the label, or the CSV path) into buffer. */
AERIAL_API aerial_status aerial_context_camera_name(const aerial_context* context, char* buffer,
                                                    int32_t capacity);

typedef struct aerial_camera_info {
  uint32_t struct_size;          /* set to sizeof(aerial_camera_info) before the call */
  char name[64];                 /* e.g. "canon-eos-5d-mark-ii" */
  char source[192];              /* provenance of the data */
  double wavelength_min_nm;      /* range of the measured data */
  double wavelength_max_nm;
} aerial_camera_info;

/* Number of built-in cameras. */
AERIAL_API aerial_status aerial_camera_count(int64_t* count);
/* Description of built-in camera index ∈ [0, count); info->struct_size must be set by the caller. */
AERIAL_API aerial_status aerial_camera_describe(int64_t index, aerial_camera_info* info);

/* ---------------------------------------------------------------------------------------------- */
/* Attenuation Γ_c(s) (Eq. 17) and textures                                                        */
/* ---------------------------------------------------------------------------------------------- */

/* Γ_c(s) for count distances (m, ≥ 0, finite) along a path of elevation angle elevation_rad
 * (0 = horizontal; [-π/2, π/2]) into gamma_rgb (count×3). Uses the context's grid (fast path). */
AERIAL_API aerial_status aerial_attenuation_compute(const aerial_context* context,
                                                    const aerial_atmosphere* atmosphere,
                                                    double elevation_rad, const double* distance_m,
                                                    int64_t count, double* gamma_rgb);

/* As aerial_attenuation_compute, but the double-precision reference: 1 nm trapezoid over 380–780 nm
 * with per-wavelength exp, whatever the context's step. Slow; for tests and error tables. */
AERIAL_API aerial_status aerial_attenuation_compute_reference(const aerial_context* context,
                                                              const aerial_atmosphere* atmosphere,
                                                              double elevation_rad,
                                                              const double* distance_m,
                                                              int64_t count, double* gamma_rgb);

typedef enum aerial_lut_layout {
  AERIAL_LUT_LAYOUT_DISTANCE = 0,             /* W×1: Γ(s) for the atmosphere's T and h0 */
  AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY = 1,   /* W×H: rows span [turbidity_min, turbidity_max] */
  AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION = 2    /* W×H: rows span view elevation [elevation_min, _max] */
} aerial_lut_layout;

/* Parse "distance" | "distance-turbidity" | "distance-elevation". */
AERIAL_API aerial_status aerial_lut_layout_from_name(const char* name, int32_t* layout);
AERIAL_API const char* aerial_lut_layout_name(int32_t layout);

typedef enum aerial_texel_format {
  AERIAL_TEXEL_FORMAT_RGBA32F = 0,  /* 4 × float32 per texel: Γ_r, Γ_g, Γ_b, 1 */
  AERIAL_TEXEL_FORMAT_RGBA16F = 1   /* 4 × IEEE half per texel */
} aerial_texel_format;

/* "rgba32f" | "rgba16f" (the EXR's "aerial.textureFormat"); NULL for an unknown value. */
AERIAL_API const char* aerial_texel_format_name(int32_t texel_format);
AERIAL_API aerial_status aerial_texel_format_from_name(const char* name, int32_t* texel_format);

/* Which row of the texel buffer (= EXR scanline) holds the first LUT row (v = 0: T_min or
 * elevation_min). TOP_DOWN: buffer row / scanline 0 is LUT row 0 (T_min); right for uploading the
 * buffer as is (glTexImage2D, D3D, Unity's Texture2D.SetPixelData put buffer row 0 at v = 0) and for
 * EXR loaders that keep scanline 0 first (OpenEXR, OpenImageIO, Unity's importer via OpenEXR order).
 * BOTTOM_UP: buffer row / scanline 0 is LUT row H−1 (T_max); for loaders that put scanline 0 at the
 * bottom of the image, i.e. at v = 1 (three.js's EXRLoader): they then hand the shader a texture with
 * T_min at v = 0, so aerial_lut_uv() is used unchanged. The EXR's "aerial.rowOrder" says which. */
typedef enum aerial_lut_row_order {
  AERIAL_LUT_ROW_ORDER_TOP_DOWN = 0,
  AERIAL_LUT_ROW_ORDER_BOTTOM_UP = 1
} aerial_lut_row_order;

/* "top-down" | "bottom-up"; NULL for an unknown value. */
AERIAL_API const char* aerial_lut_row_order_name(int32_t row_order);
AERIAL_API aerial_status aerial_lut_row_order_from_name(const char* name, int32_t* row_order);

typedef struct aerial_lut_desc {
  uint32_t struct_size;
  int32_t layout;            /* aerial_lut_layout. Default AERIAL_LUT_LAYOUT_DISTANCE */
  int32_t width;             /* distance texels, [2, 16384]. Default 256 */
  int32_t height;            /* rows, [1, 16384]; forced to 1 for AERIAL_LUT_LAYOUT_DISTANCE. Default 64 */
  int32_t texel_format;      /* aerial_texel_format. Default AERIAL_TEXEL_FORMAT_RGBA32F */
  double max_distance_m;     /* s at the last texel column, > 0. Default 100000 */
  double turbidity_min;      /* distance-turbidity rows. Default 1 */
  double turbidity_max;      /* Default 20 */
  double elevation_min_rad;  /* distance-elevation rows. Default 0 */
  double elevation_max_rad;  /* Default π/2 */
  /* --- appended for the row order (a shorter struct_size reads as AERIAL_LUT_ROW_ORDER_TOP_DOWN) --- */
  int32_t row_order;         /* aerial_lut_row_order. Default AERIAL_LUT_ROW_ORDER_TOP_DOWN */
} aerial_lut_desc;

AERIAL_API aerial_status aerial_lut_desc_defaults(aerial_lut_desc* desc);

/* Bytes a LUT with this descriptor needs (width × height × 4 × 4 or 2; rows packed, no padding). */
AERIAL_API aerial_status aerial_lut_size_bytes(const aerial_lut_desc* desc, uint64_t* size_bytes);

/* Fill a LUT into texels (capacity_bytes checked). For AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY the
 * atmosphere's turbidity is ignored; for the other layouts it is used. Row-major, buffer row 0
 * first; buffer row r holds LUT row j = r (row_order TOP_DOWN, the default) or j = H−1−r (BOTTOM_UP).
 *
 * Texel mapping (the shader include's aerial_lut_uv() reproduces it):
 *   column i ∈ [0, W−1] holds s_i = max_distance_m · (i / (W−1))³,  i.e.  u = cbrt(s / s_max);
 *   row j ∈ [0, H−1], with v = j / (H−1):
 *     distance-turbidity: T_j = T_min + ε·((1 + (T_max − T_min)/ε)^v − 1), ε = AERIAL_LUT_TURBIDITY_EPSILON,
 *                         i.e. v = ln(1 + (T − T_min)/ε) / ln(1 + (T_max − T_min)/ε);
 *     distance-elevation: w(α_j) = w(α_min) + (w(α_max) − w(α_min))·v, w(α) = sign(α)·sqrt(|α|/(π/2)).
 *   A bilinear sampler at normalised coordinates ((u·(W−1) + 0.5)/W, (v·(H−1) + 0.5)/H) returns Γ.
 * AERIAL_LUT_TURBIDITY_EPSILON (0.25) is defined in aerial/constants.h. */
AERIAL_API aerial_status aerial_lut_fill(const aerial_context* context,
                                         const aerial_atmosphere* atmosphere,
                                         const aerial_lut_desc* desc, void* texels,
                                         uint64_t capacity_bytes);

/* Parameters of a texel position: x ∈ [0, W−1] (column, may be fractional), y ∈ [0, H−1] (buffer
 * row, counted from buffer row 0 / EXR scanline 0, so it honours row_order).
 * *distance_m gets s; *row_parameter gets T (distance-turbidity), α in rad (distance-elevation) or
 * the atmosphere-independent 0 (distance). */
AERIAL_API aerial_status aerial_lut_texel_to_params(const aerial_lut_desc* desc, double x, double y,
                                                    double* distance_m, double* row_parameter);

/* Inverse: normalised texture coordinates (u_tex, v_tex) ∈ [0,1]² to sample for (s, parameter),
 * including the half-texel offsets; s and the parameter are clamped to the LUT's range. v_tex is
 * measured from buffer row 0 (the texels as filled, uploaded as is): with row_order BOTTOM_UP it is
 * 1 − the TOP_DOWN v_tex. A bottom-up loader (three.js EXRLoader) reading a BOTTOM_UP file flips
 * the rows back: sample it at the TOP_DOWN v_tex (= the shader's aerial_lut_uv()). */
AERIAL_API aerial_status aerial_lut_params_to_uv(const aerial_lut_desc* desc, double distance_m,
                                                 double row_parameter, double* u_tex,
                                                 double* v_tex);

/* Write a filled LUT as an OpenEXR file (channels R, G, B, A; FLOAT or HALF as the texel format),
 * scanline r = buffer row r. The header carries the descriptor, so a file cannot be read wrong:
 *   string "aerial.layout"      "distance" | "distance-turbidity" | "distance-elevation"
 *   int    "aerial.width", "aerial.height" (texels; height 1 for distance)
 *   float  "aerial.maxDistanceM"
 *   float  "aerial.turbidityMin", "aerial.turbidityMax"       (distance-turbidity only)
 *   float  "aerial.elevationMinRad", "aerial.elevationMaxRad" (distance-elevation only)
 *   string "aerial.mapping"     name and formula, e.g. "cbrt-distance/log-turbidity: u=cbrt(s/s_max);
 *                               v=ln(1+(T-T_min)/eps)/ln(1+(T_max-T_min)/eps); eps=0.25; ..."
 *   string "aerial.rowOrder"    "top-down: scanline 0 is row 0 = T_min" (or "= elevation min") |
 *                               "bottom-up: scanline 0 is row H-1 = T_max" (or "= elevation max")
 *   string "aerial.textureFormat" "rgba32f" | "rgba16f";  string "aerial.version" (library version)
 * `aerial lut --json` prints the same fields (snake_case names, see docs/cli.md). */
AERIAL_API aerial_status aerial_lut_write_exr(const aerial_lut_desc* desc, const void* texels,
                                              const char* path);

/* ---------------------------------------------------------------------------------------------- */
/* Images                                                                                         */
/* ---------------------------------------------------------------------------------------------- */

typedef enum aerial_pixel_format {
  AERIAL_PIXEL_FORMAT_RGB8 = 0,
  AERIAL_PIXEL_FORMAT_RGBA8 = 1,
  AERIAL_PIXEL_FORMAT_BGR8 = 2,
  AERIAL_PIXEL_FORMAT_RGB32F = 3,
  AERIAL_PIXEL_FORMAT_RGBA32F = 4,
  AERIAL_PIXEL_FORMAT_R32F = 5,   /* depth (m) or luminance */
  AERIAL_PIXEL_FORMAT_R8 = 6      /* masks: 0 = off, non-zero = on */
} aerial_pixel_format;

/* "rgb8" | "rgba8" | "bgr8" | "rgb32f" | "rgba32f" | "r32f" | "r8"; NULL for an unknown value. */
AERIAL_API const char* aerial_pixel_format_name(int32_t format);
AERIAL_API aerial_status aerial_pixel_format_from_name(const char* name, int32_t* format);

typedef enum aerial_transfer_function {
  AERIAL_TRANSFER_FUNCTION_LINEAR = 0,
  AERIAL_TRANSFER_FUNCTION_SRGB = 1  /* IEC 61966-2-1 encoding; the default meaning of 8-bit colour */
} aerial_transfer_function;

/* "linear" | "srgb"; NULL for an unknown value. */
AERIAL_API const char* aerial_transfer_function_name(int32_t transfer);
AERIAL_API aerial_status aerial_transfer_function_from_name(const char* name, int32_t* transfer);

/* Non-owning view of pixels (only ever borrowed: nothing frees a view). stride_bytes ≥ width ×
 * bytes per pixel; float formats need data and stride_bytes 4-byte aligned. */
typedef struct aerial_image_view {
  void* data;
  int32_t width;
  int32_t height;
  int64_t stride_bytes;
  int32_t format;    /* aerial_pixel_format */
  int32_t transfer;  /* aerial_transfer_function; ignored for R32F and R8 */
} aerial_image_view;

/* Bytes per pixel of a format (0 for an unknown one). */
AERIAL_API int32_t aerial_pixel_format_bytes(int32_t format);

/* An image the library allocated (aerial_image_create, aerial_image_load, aerial_video_read,
 * aerial_capture_frame): opaque, owns its pixels; released by aerial_image_destroy. */
typedef struct aerial_image aerial_image;

/* A zeroed image of a format; width and height in [1, 65536], rows packed. */
AERIAL_API aerial_status aerial_image_create(int32_t width, int32_t height, int32_t format,
                                             int32_t transfer, aerial_image** image);

/* Load PNG/JPEG (8-bit sRGB → RGB8 or RGBA8; palette, grey and 16-bit PNGs are converted) or EXR
 * (linear → RGB32F, RGBA32F or R32F: channels R, G, B (and A); else Z; else Y; else a file's one
 * channel other than A; other channel sets are AERIAL_ERROR_PARSE naming them) by extension into a
 * new image. Input files must be regular files (AERIAL_ERROR_IO naming the type found: a FIFO, a
 * device) of at most 4 GiB. The file's first
 * bytes must be its extension's format (another format, e.g. a WebP named .png:
 * AERIAL_ERROR_UNSUPPORTED; no known format: AERIAL_ERROR_PARSE). The size the file declares (PNG
 * IHDR, JPEG SOFn, EXR dataWindow) is checked against the context's pixel limit
 * (aerial_context_options.max_image_pixels; context NULL: AERIAL_DEFAULT_MAX_IMAGE_PIXELS) before
 * anything is allocated: AERIAL_ERROR_INVALID_ARGUMENT naming the size and the limit. A damaged file
 * (cut short, a bad CRC, corrupt compressed data) is AERIAL_ERROR_PARSE naming it, never a partly
 * decoded image; the decoders print nothing. aerial_video_read of an image sequence loads the same
 * way. All three formats are in the core library (no media component needed). EXR decodes on the context's thread_count threads (context NULL: all cores; OpenEXR's
 * worker pool as aerial_image_save_options describes), and so do the PNG files aerial_image_save
 * writes (by their strips). */
AERIAL_API aerial_status aerial_image_load(const aerial_context* context, const char* path,
                                           aerial_image** image);

/* A view of the image's pixels, valid until aerial_image_destroy (write through it freely). */
AERIAL_API aerial_status aerial_image_borrow(const aerial_image* image, aerial_image_view* view);

/* Free an image and its pixels; NULL is allowed. Always AERIAL_OK. */
AERIAL_API aerial_status aerial_image_destroy(aerial_image* image);

typedef enum aerial_exr_compression { /* all lossless */
  AERIAL_EXR_COMPRESSION_NONE = 0,
  AERIAL_EXR_COMPRESSION_RLE = 1,
  AERIAL_EXR_COMPRESSION_ZIPS = 2,   /* zlib, one scanline per block */
  AERIAL_EXR_COMPRESSION_ZIP = 3,    /* zlib, 16 scanlines per block */
  AERIAL_EXR_COMPRESSION_PIZ = 4     /* wavelet + Huffman */
} aerial_exr_compression;

/* NONE writes at memory speed (files as large as the pixels); RLE is nearly as fast and shrinks flat
 * areas; ZIPS and ZIP deflate; PIZ suits noisy photographic content.
 * "none" | "rle" | "zips" | "zip" | "piz"; NULL for an unknown value. */
AERIAL_API const char* aerial_exr_compression_name(int32_t compression);
AERIAL_API aerial_status aerial_exr_compression_from_name(const char* name, int32_t* compression);

/* How aerial_image_save encodes. Bad values: AERIAL_ERROR_INVALID_ARGUMENT naming the field.
 * Threads: OpenEXR compresses on one process-wide worker pool (Imf::globalThreadCount, 0 unless the
 * program sets it). An EXR save or load on N > 1 threads keeps N blocks in flight and, when that
 * pool is smaller than N, grows it to N (Imf::setGlobalThreadCount); it never shrinks it. A host
 * that manages the pool itself passes thread_count = 1 and sets its own size. PNG is encoded by
 * horizontal strips (up to 32, the same file on any number of threads) on thread_count threads;
 * each strip's deflate stream starts afresh (files grow by well under 1%), and an ancillary chunk
 * records where, so that aerial_image_load decodes the strips on several threads too (other
 * decoders skip the chunk). */
typedef struct aerial_image_save_options {
  uint32_t struct_size;
  int32_t exr_compression;  /* aerial_exr_compression. Default AERIAL_EXR_COMPRESSION_ZIP */
  int32_t png_level;        /* zlib level, [0, 9] (0: stored). Default 1: the fastest, runs only
                               (zlib's Z_RLE), on photographs as small as higher levels */
  int32_t jpeg_quality;     /* [1, 100]. Default 95 */
  int32_t thread_count;     /* EXR encode and PNG encode threads, [0, 1024]; 0 = all cores.
                               Default 0 */
} aerial_image_save_options;

AERIAL_API aerial_status aerial_image_save_options_defaults(aerial_image_save_options* options);

/* Save a view: PNG/JPEG (8-bit formats, or float encoded to sRGB 8-bit) or EXR (float, or 8-bit
 * decoded to linear float) by extension; options NULL: the defaults. Like every file the library
 * writes (aerial_lut_write_exr too), the file is never lost: it is encoded in memory, written to a
 * temporary file in the target's directory (every write checked), closed and renamed over the
 * target, so the target holds the old file or the whole new one. Power-loss durability is asked for
 * with AERIAL_FSYNC=1 in the environment: the file is then fsync'ed (checked) before the rename and
 * its directory after it. On any failure (a full disk, EFBIG, EIO) the status is AERIAL_ERROR_IO, an existing
 * file is unchanged and the temporary file is removed. A symlink is followed (the file it points to
 * is replaced, the link stays); a target that is not a regular file (a directory, /dev/full or
 * another device, a FIFO, a link to one, a dangling link) is refused with AERIAL_ERROR_IO and
 * nothing is written. An existing file keeps its permission bits, and its owner and group where
 * the caller may set them (root; another caller keeps the group it belongs to, else the file
 * becomes the caller's); a new one gets 0666 & ~umask. A hard link is replaced: the target's name
 * gets the new file, the file's other names keep the old one. The temporary file is
 * .aerial-<pid>-<n>.tmp; one left by a writer that died mid-write is removed by the next write
 * into that directory. */
AERIAL_API aerial_status aerial_image_save(const char* path, const aerial_image_view* image,
                                           const aerial_image_save_options* options);

/* ---------------------------------------------------------------------------------------------- */
/* Camera capture (libcamera)                                                                     */
/* ---------------------------------------------------------------------------------------------- */

/* Capture is in the media component (libaerial_media.so, see aerial_video_open), built with
 * libcamera (AERIAL_WITH_LIBCAMERA). 1 if that component is present and has libcamera, else 0. */
AERIAL_API int32_t aerial_capture_available(void);
/* Number of cameras libcamera sees (0 on a machine without any). AERIAL_ERROR_UNSUPPORTED, the
 * message naming what is missing, without the media component or without libcamera. */
AERIAL_API aerial_status aerial_capture_camera_count(int64_t* count);
/* libcamera id of camera index ∈ [0, count) into buffer. */
AERIAL_API aerial_status aerial_capture_camera_id(int64_t index, char* buffer, int32_t capacity);
/* Capture one still frame (8-bit sRGB, RGB8 or BGR8) from camera index into a new image, waiting at
 * most timeout_ms. Calls on the same camera are serialised internally. */
AERIAL_API aerial_status aerial_capture_frame(int64_t index, int32_t timeout_ms,
                                              aerial_image** image);

/* ---------------------------------------------------------------------------------------------- */
/* Camera projections (sky frames)                                                                 */
/* ---------------------------------------------------------------------------------------------- */

typedef enum aerial_projection_kind {
  AERIAL_PROJECTION_KIND_FISHEYE_EQUIDISTANT = 0, /* r = f·θ; circle of radius min(W,H)/2 spans fov */
  AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID = 1,   /* r = 2f·sin(θ/2) */
  AERIAL_PROJECTION_KIND_EQUIRECTANGULAR = 2,     /* top row zenith, bottom nadir, left edge = north */
  AERIAL_PROJECTION_KIND_KANNALA_BRANDT = 3,      /* OpenCV cv::fisheye with K and D */
  AERIAL_PROJECTION_KIND_FISHEYE_POLYNOMIAL = 4,  /* r = radius_px·(c1θ + c2θ² + … + c6θ⁶) */
  AERIAL_PROJECTION_KIND_PINHOLE = 5              /* OpenCV pinhole: K and D = (k1, k2, p1, p2) */
} aerial_projection_kind;

/* Parse "fisheye-equidistant" | "fisheye-equisolid" | "equirectangular" | "kannala-brandt" |
 * "fisheye-polynomial" | "pinhole". */
AERIAL_API aerial_status aerial_projection_kind_from_name(const char* name, int32_t* kind);
AERIAL_API const char* aerial_projection_kind_name(int32_t kind);

typedef struct aerial_projection {
  uint32_t struct_size;
  int32_t kind;            /* aerial_projection_kind. Default fisheye-equidistant */
  int32_t width;           /* image size in pixels (must match the frame) */
  int32_t height;
  double fov_rad;          /* fisheye field of view across the image circle. Default π */
  double north_rad;        /* fisheye: azimuth at the image top; equirectangular: at the left edge.
                              Upward fisheye: north at top, east at the LEFT. Default 0 */
  double camera_matrix[9]; /* Kannala–Brandt K (row-major fx 0 cx; 0 fy cy; 0 0 1) */
  double distortion[4];    /* Kannala–Brandt D (k1..k4) */
  double rotation[9];      /* camera→world (ENU-up frame) rotation for tilted rigs, row-major.
                              Default identity (optical axis = zenith) */
  double center_offset_px[2]; /* fisheye kinds: optical centre − image centre (x right, y down).
                                 Default (0, 0) */
  double radius_px;        /* fisheye kinds: image-circle radius in pixels; 0 = min(W,H)/2.
                              Default 0 */
  double radial_polynomial[6]; /* fisheye polynomial: c1..c6 of r/radius_px = Σ c_k θ^k; c1 > 0
                                  (the Kider rig's Sigma 8 mm: 0.7230, 0.0252, −0.0499, −0.0004325) */
  int32_t mirrored;        /* 1: the image is a map of the sky (east right of north), not the sky
                              seen from below. Default 0 */
} aerial_projection;

AERIAL_API aerial_status aerial_projection_defaults(aerial_projection* projection);

/* Read K and D from an OpenCV YAML/JSON calibration file (keys "K"/"camera_matrix" and "D"/
 * "distortion_coefficients") and set kind to Kannala–Brandt. */
AERIAL_API aerial_status aerial_projection_load_calibration(aerial_projection* projection,
                                                           const char* path);

/* Sky direction seen at pixel (x, y) (pixel centres at integer + 0.5). *valid = 0 outside the
 * image circle or the projection's domain (direction then untouched). */
AERIAL_API aerial_status aerial_projection_pixel_to_direction(const aerial_projection* projection,
                                                             double x, double y,
                                                             aerial_direction* direction,
                                                             int32_t* valid);
/* Pixel where a direction lands; *valid = 0 when it is outside the image. */
AERIAL_API aerial_status aerial_projection_direction_to_pixel(const aerial_projection* projection,
                                                             aerial_direction direction,
                                                             double* x, double* y,
                                                             int32_t* valid);

/* ---------------------------------------------------------------------------------------------- */
/* Camera profiles (docs/camera_profile.md)                                                        */
/* ---------------------------------------------------------------------------------------------- */

/* What a camera does to the light between the sky and the frame's values: its inverse response per
 * channel, black and saturation levels, vignetting, geometry (an aerial_projection), exposure. Read
 * from a versioned JSON file ({"aerial_camera_profile": 1, ...}; unknown keys are refused, naming
 * them). Immutable once loaded: every call on a profile is thread-safe. Estimation linearises the
 * pixels it samples through it (aerial_estimate_options.camera_profile). */
typedef struct aerial_camera_profile aerial_camera_profile;

typedef enum aerial_response_kind {
  AERIAL_RESPONSE_KIND_LINEAR = 0, /* linear radiance = u (u: the code value, black level removed) */
  AERIAL_RESPONSE_KIND_SRGB = 1,   /* the IEC 61966-2-1 decode of u */
  AERIAL_RESPONSE_KIND_GAMMA = 2,  /* u^exponent */
  AERIAL_RESPONSE_KIND_TABLE = 3   /* per channel, N samples of the inverse response at u = k/(N−1),
                                      linearly interpolated */
} aerial_response_kind;

/* "linear" | "srgb" | "gamma" | "table"; NULL for an unknown value. */
AERIAL_API const char* aerial_response_kind_name(int32_t response_kind);
AERIAL_API aerial_status aerial_response_kind_from_name(const char* name, int32_t* response_kind);

typedef struct aerial_camera_profile_info {
  uint32_t struct_size;
  int32_t version;              /* the file's "aerial_camera_profile" */
  int32_t has_response;         /* 0: the file has no response (the frame's transfer applies) */
  int32_t response_kind;        /* aerial_response_kind (LINEAR when has_response is 0) */
  double response_exponent;     /* GAMMA's exponent; 1 otherwise */
  int64_t response_table_count; /* TABLE: N samples per channel; 0 otherwise */
  const double* response_table_red;   /* TABLE: the inverse responses (N each), owned by the */
  const double* response_table_green; /* profile (valid until its destroy); NULL otherwise */
  const double* response_table_blue;
  double black_level;           /* normalised code value of no light (0 when the file has none) */
  double saturation_level;      /* normalised code value from which a channel is clipped (1 when
                                   the file has none) */
  int32_t has_saturation_level; /* 1 when the file gives it (it then replaces
                                   aerial_estimate_options.saturation_level) */
  int32_t has_vignetting;
  double vignetting_center_px[2];    /* observed = true·(1 + a2ρ² + a4ρ⁴ + a6ρ⁶), */
  double vignetting_radius_px;       /* ρ = distance from the centre / radius_px */
  double vignetting_coefficients[3]; /* a2, a4, a6 */
  int32_t has_geometry;         /* 1: aerial_camera_profile_projection gives it */
  int32_t has_exposure;
  double exposure_time_s;       /* NaN when not given (informational) */
  double exposure_iso;
  double exposure_f_number;
} aerial_camera_profile_info;

/* Read a profile from a JSON file: a regular file of at most 4 MiB, nested at most 16 levels.
 * AERIAL_ERROR_IO when it cannot be read, AERIAL_ERROR_PARSE naming the file and the key (and the
 * line) when it is malformed, has an unknown key or a value out of range, or a newer version.
 * context may be NULL (a profile does not depend on one). */
AERIAL_API aerial_status aerial_camera_profile_load(const aerial_context* context, const char* path,
                                                    aerial_camera_profile** profile);
/* The same from JSON text of length bytes (not NUL-terminated necessarily). */
AERIAL_API aerial_status aerial_camera_profile_from_json(const char* text, int64_t length,
                                                         aerial_camera_profile** profile);
/* NULL is allowed. Always AERIAL_OK. A tracker keeps its own copy: destroying the profile after
 * aerial_tracker_create is allowed; an estimate's options must not outlive it. */
AERIAL_API aerial_status aerial_camera_profile_destroy(aerial_camera_profile* profile);
/* The profile's fields into *info (info->struct_size set by the caller: aerial_camera_profile_info
 * of this header). */
AERIAL_API aerial_status aerial_camera_profile_describe(const aerial_camera_profile* profile,
                                                        aerial_camera_profile_info* info);
/* Its "name" and "sensitivity" (a built-in camera name for aerial_context_set_camera) into buffer;
 * "" when the file has none. */
AERIAL_API aerial_status aerial_camera_profile_name(const aerial_camera_profile* profile,
                                                    char* buffer, int32_t capacity);
AERIAL_API aerial_status aerial_camera_profile_sensitivity(const aerial_camera_profile* profile,
                                                           char* buffer, int32_t capacity);
/* Its geometry into *projection (struct_size set by the caller); AERIAL_ERROR_NO_DATA when the
 * file has none. */
AERIAL_API aerial_status aerial_camera_profile_projection(const aerial_camera_profile* profile,
                                                          aerial_projection* projection);
/* Pixel (x, y) of a frame linearised as estimation does: rgb[3] = relative linear radiance (black
 * level removed, inverse response, divided by the vignetting gain); *clipped = 1 when a channel is
 * at or above the saturation level (rgb then as computed). */
AERIAL_API aerial_status aerial_camera_profile_linear_rgb(const aerial_camera_profile* profile,
                                                          const aerial_image_view* frame,
                                                          int64_t x, int64_t y, double rgb[3],
                                                          int32_t* clipped);

/* ---------------------------------------------------------------------------------------------- */
/* Sun                                                                                            */
/* ---------------------------------------------------------------------------------------------- */

typedef struct aerial_sun_query {
  uint32_t struct_size;
  double unix_time_s;     /* UTC seconds since 1970-01-01T00:00:00Z (fractional allowed) */
  double latitude_deg;    /* [-90, 90], north positive */
  double longitude_deg;   /* [-180, 180], east positive */
  double elevation_m;     /* observer elevation. Default 0 */
  double pressure_mbar;   /* for refraction. Default 1013.25 */
  double temperature_c;   /* for refraction. Default 12 */
  double delta_t_s;       /* TT − UT1. Default 69.0 */
} aerial_sun_query;

AERIAL_API aerial_status aerial_sun_query_defaults(aerial_sun_query* query);

typedef struct aerial_sun_position {
  uint32_t struct_size;
  double zenith_rad;           /* topocentric, without refraction */
  double azimuth_rad;          /* clockwise from north */
  double apparent_zenith_rad;  /* with atmospheric refraction */
} aerial_sun_position;

/* Fill struct_size (and zeros) before aerial_sun_position_compute. */
AERIAL_API aerial_status aerial_sun_position_defaults(aerial_sun_position* position);

/* Solar position (NREL SPA, Reda & Andreas 2008). */
AERIAL_API aerial_status aerial_sun_position_compute(const aerial_sun_query* query,
                                                     aerial_sun_position* position);

/* Parse an ISO 8601 UTC time ("2013-05-27T15:45:00Z") into seconds since the Unix epoch. */
AERIAL_API aerial_status aerial_utc_parse(const char* text, double* unix_time_s);

/* A fisheye's geometry from the sun. Each fix is a frame's time as its clock gives it and the
 * sun's pixel in it (found or hand-labelled). For each handedness and each whole-hour clock offset
 * in [−max_clock_offset_h, +max], the sun's apparent direction at that time comes from the solar
 * position and Gauss–Newton fits the optical centre, the scale (equidistant, r = k·θ) and north to
 * the pixels; the lowest RMS wins. A clock off by whole hours comes out as clock_offset_h, not as
 * a lens centre moved to fit the wrong suns. */
typedef struct aerial_sun_fix {
  double unix_time_s;  /* the frame's time by its own clock (UTC seconds as it reads them) */
  double x;            /* the sun's pixel (pixel centres at integer + 0.5) */
  double y;
} aerial_sun_fix;

typedef struct aerial_sun_fit_options {
  uint32_t struct_size;
  double latitude_deg;        /* [-90, 90], north positive */
  double longitude_deg;       /* [-180, 180], east positive */
  double elevation_m;         /* observer elevation. Default 0 */
  int32_t width;              /* the frames' size in pixels */
  int32_t height;
  int32_t max_clock_offset_h; /* whole-hour clock offsets searched, [0, 24]. Default 14 */
} aerial_sun_fit_options;

AERIAL_API aerial_status aerial_sun_fit_options_defaults(aerial_sun_fit_options* options);

typedef struct aerial_sun_fit_result {
  uint32_t struct_size;
  int32_t clock_offset_h;  /* hours to add to the frames' clock to get UTC */
  double pixels_per_rad;   /* k of r = k·θ */
  double rms_px;           /* RMS distance of the predicted sun from the fixes */
  double rms_rad;          /* the same as an angle */
  int64_t fix_count;       /* the fixes used */
} aerial_sun_fit_result;

AERIAL_API aerial_status aerial_sun_fit_result_defaults(aerial_sun_fit_result* result);

/* Fit an equidistant fisheye to count ≥ 4 fixes: *projection gets kind, width, height,
 * center_offset_px, radius_px (half the smaller side), fov_rad, north_rad and mirrored (every other
 * field its default); *result the clock offset and the residual. NO_DATA when no offset puts the
 * sun above the horizon at every fix. */
AERIAL_API aerial_status aerial_projection_fit_to_sun(const aerial_sun_fix* fixes, int64_t count,
                                                      const aerial_sun_fit_options* options,
                                                      aerial_projection* projection,
                                                      aerial_sun_fit_result* result);

/* Find the sun in a sky frame (saturated disk, else brightest blob). *confidence ∈ [0,1]. */
AERIAL_API aerial_status aerial_sun_detect(const aerial_image_view* sky,
                                           const aerial_projection* projection,
                                           aerial_direction* sun, double* confidence);

/* ---------------------------------------------------------------------------------------------- */
/* Turbidity estimation (Sect. 3, Eq. 9)                                                          */
/* ---------------------------------------------------------------------------------------------- */

typedef enum aerial_robust_mode {
  AERIAL_ROBUST_MODE_AUTO = 0,    /* RANSAC only when the clean fit's residuals show outliers */
  AERIAL_ROBUST_MODE_OFF = 1,
  AERIAL_ROBUST_MODE_RANSAC = 2
} aerial_robust_mode;

/* "auto" | "off" | "ransac"; NULL for an unknown value. */
AERIAL_API const char* aerial_robust_mode_name(int32_t robust_mode);
AERIAL_API aerial_status aerial_robust_mode_from_name(const char* name, int32_t* robust_mode);

typedef enum aerial_termination {
  AERIAL_TERMINATION_CONVERGED = 0,      /* T is a minimum of Eq. 9; usable */
  AERIAL_TERMINATION_NO_CONVERGENCE = 1, /* iteration limit; T is the best seen, usable with care */
  AERIAL_TERMINATION_FAILURE = 2         /* T is not usable */
} aerial_termination;

/* "converged" | "no-convergence" | "failure"; NULL for an unknown value. */
AERIAL_API const char* aerial_termination_name(int32_t termination);
AERIAL_API aerial_status aerial_termination_from_name(const char* name, int32_t* termination);

/* Flags in aerial_estimate_result.flags: AERIAL_ESTIMATE_RANSAC_SKIPPED, _RANSAC_USED, _SUN_REFINED,
 * _AT_BOUND, _AIRLIGHT_SET, _POOR_FIT, _HIGH_RESIDUAL, _FEW_INLIERS, _SUN_MOVED and _NO_STRUCTURE,
 * defined (and explained) in aerial/constants.h. */

/* Values of aerial_estimate_options.refine_sun */
#define AERIAL_REFINE_SUN_OFF 0
#define AERIAL_REFINE_SUN_FULL 1    /* zenith and azimuth (a sun detected in the frame, or guessed) */
#define AERIAL_REFINE_SUN_AZIMUTH 2 /* azimuth only: a sun from time and place has the right
                                       elevation; a camera's heading (compass) error moves only the
                                       azimuth */

/* A display-referred camera frame (8-bit JPEG/PNG) holds values ∝ luminance^p after its sRGB
 * decode, p the response exponent of its unknown tone curve (sky cameras: 0.4–0.7). p scales every
 * log contrast of the sky alike while T changes its shape, so on a frame with enough sky the two
 * are fitted together (docs/equations.md §3). */
typedef enum aerial_response_mode {
  AERIAL_RESPONSE_MODE_AUTO = 0,         /* fit p for 8-bit frames; hold p = response_exponent for
                                            float frames and explicit samples */
  AERIAL_RESPONSE_MODE_HELD = 1,         /* p = options.response_exponent */
  AERIAL_RESPONSE_MODE_FIT_EXPONENT = 2  /* fit p in [0.2, 3] with T */
} aerial_response_mode;

/* "auto" | "held" | "fit-exponent"; NULL for an unknown value. */
AERIAL_API const char* aerial_response_mode_name(int32_t response_mode);
AERIAL_API aerial_status aerial_response_mode_from_name(const char* name, int32_t* response_mode);

typedef struct aerial_estimate_options {
  uint32_t struct_size;
  int64_t sample_count;        /* N random sky pixels, in [1, 100000]. Default 100. The sampler
                                  draws at most min(1000·N + 100000, 4·10^6) pixels, so a frame
                                  with no usable sky returns NO_DATA within about a second */
  uint64_t seed;               /* Default 1; the same seed gives the same result */
  int32_t robust_mode;         /* aerial_robust_mode. Default AUTO */
  int64_t ransac_iterations;   /* Default 50 */
  double ransac_threshold;     /* inlier threshold on the relative residual |model − image| / model
                                  of the luminance ratios (auto mode: RANSAC runs when more than
                                  max(2, N/50) samples exceed it). Default 0.05 */
  int32_t refine_sun;          /* AERIAL_REFINE_SUN_*: refine the sun jointly with T. Default OFF */
  double min_elevation_rad;    /* reject samples lower than this. Default 5° */
  double sun_exclusion_rad;    /* reject samples within this angle of the sun. Default 5° */
  double saturation_level;     /* reject samples with a channel code/255 ≥ this (8-bit frames; float
                                  frames are taken as unclipped HDR; above 1 rejects none). Default
                                  0.98 */
  double dark_level;           /* reject samples with Y ≤ this (normalised). Default 0.002 */
  double turbidity_min;        /* solver bounds; 0 = the sky model's bound (Preetham 1.7 and 25,
                                  Hosek–Wilkie 1 and 10). Default 0 */
  double turbidity_max;        /* Default 0 */
  double luminance_weights[3]; /* Y row of the camera RGB→XYZ matrix, each |w| ≤ 1e6. Default
                                  Rec.709 */
  const aerial_image_view* sky_mask; /* optional R8 mask, same size as the frame; NULL = all */
  /* --- appended for the sky models (a shorter struct_size is accepted) --- */
  int32_t sky_model;           /* aerial_sky_model. Default PREETHAM */
  double ground_albedo;        /* Hosek–Wilkie's ground albedo ∈ [0, 1]. Default 0.2 */
  double sun_search_rad;       /* refine_sun: coarse search of the sun over this radius around the
                                  given one before LM. Default 25° */
  double circumsolar_rad;      /* samples this close to the (searched) sun are not fitted when the
                                  sky shows model error beyond its noise (always for explicit
                                  samples): both models are worst there. 0 = fit all. Default 10° */
  double poor_fit_residual_rms;    /* POOR_FIT above this RMS log residual. Default 0.2
                                      (a clear measured sky: 0.09–0.14) */
  double poor_fit_inlier_fraction; /* POOR_FIT below this inlier fraction. Default 0.5 */
  double poor_fit_sun_moved_rad;   /* POOR_FIT when the refined sun moved more. Default 20° */
  int32_t response_mode;       /* aerial_response_mode. Default AUTO */
  double response_exponent;    /* p with AERIAL_RESPONSE_MODE_HELD (value ∝ luminance^p after the
                                  frame's transfer is decoded), in [0.2, 3]. Default 1 (linear) */
  /* --- appended for camera profiles (a shorter struct_size reads as NULL) --- */
  const aerial_camera_profile* camera_profile; /* NULL (the defaults): none. Sampled pixels are
                                  linearised through it (black level, inverse response,
                                  vignetting); its response replaces the fitted exponent (AUTO
                                  holds p = response_exponent); its saturation level, when given,
                                  replaces saturation_level; its geometry is used when the
                                  projection argument is NULL. Borrowed for the call */
} aerial_estimate_options;

AERIAL_API aerial_status aerial_estimate_options_defaults(aerial_estimate_options* options);

typedef struct aerial_estimate_result {
  uint32_t struct_size;
  double turbidity;
  double turbidity_sigma;     /* 1σ from the fit's curvature and residuals; +inf where the sky
                                 has no usable structure (AERIAL_ESTIMATE_NO_STRUCTURE) */
  int32_t termination;        /* aerial_termination */
  int64_t iterations;         /* LM iterations of the final fit */
  double initial_cost;        /* Eq. 9 / 2 at the start of the final LM */
  double final_cost;
  int64_t samples_used;
  int64_t inliers;
  int32_t robust_used;        /* 1 if RANSAC decided the result */
  uint32_t flags;             /* AERIAL_ESTIMATE_* */
  aerial_direction sun;       /* the sun used (refined if asked) */
  double airlight_rgb[3];     /* linear, same scale as the frame; set when AIRLIGHT_SET */
  /* --- appended for the sky models (a shorter struct_size is accepted) --- */
  int32_t sky_model;          /* the model fitted (aerial_sky_model) */
  int64_t circumsolar_excluded; /* samples left out within circumsolar_rad of the sun */
  double ground_albedo;       /* the albedo assumed (Hosek–Wilkie) */
  double attenuation_turbidity;       /* the T that drives Γ, LUTs and apply (= turbidity for
                                         Preetham; the Preetham equivalent for Hosek–Wilkie) */
  double attenuation_turbidity_sigma; /* its 1σ */
  double residual_rms;        /* RMS log-luminance residual over the inliers (≈ relative) */
  double model_sigma;         /* the model-error scale found beyond the input's noise */
  double response_exponent;   /* p: fitted (flag RESPONSE_FITTED) or as held */
  double response_exponent_sigma;        /* its 1σ; 0 when held */
  double turbidity_response_correlation; /* corr(T, p) of the fit; 0 when p is held */
  double turbidity_sigma_fit; /* σ_T from the fit's curvature alone (independent residuals) */
  double turbidity_sigma_sky; /* σ_T from a jackknife over 16 sectors of the sky (correlated
                                 residuals); turbidity_sigma is the larger of the two. NaN
                                 when not run: a sky the model fits to within its noise */
  double sun_mismatch_cost_ratio; /* the lowest mean squared residual of a sun far from the fitted
                                     one over the fitted sun's (1: none fits better; below
                                     AERIAL_SUN_MISMATCH_COST_RATIO: flag SUN_MISMATCH) */
} aerial_estimate_result;

AERIAL_API aerial_status aerial_estimate_result_defaults(aerial_estimate_result* result);

/* Estimate T from a sky frame and the sun direction. Reads only the sampled pixels (and 128 random
 * pixels of the 10° horizon band for airlight_rgb). AERIAL_ERROR_NO_DATA (with the rejection counts
 * in the message) when fewer than 3 usable sky samples are found; AERIAL_ERROR_NOT_CONVERGED when
 * the fit failed, with *result filled (termination = FAILURE). On a sky without usable structure
 * the status is AERIAL_OK, result->flags has AERIAL_ESTIMATE_NO_STRUCTURE and aerial_last_error()
 * says why (the one success that sets the message; aerial_turbidity_estimate_samples too).
 * projection may be NULL when options->camera_profile has a geometry (that geometry is used). */
AERIAL_API aerial_status aerial_turbidity_estimate(const aerial_image_view* sky,
                                                   const aerial_projection* projection,
                                                   aerial_direction sun,
                                                   const aerial_estimate_options* options,
                                                   aerial_estimate_result* result);

/* Estimate T from explicit samples (sky scanners, spectroradiometers): count directions and
 * relative luminances (any positive scale). sample_count and the image filters are ignored. */
AERIAL_API aerial_status aerial_turbidity_estimate_samples(const aerial_direction* directions,
                                                           const double* luminance, int64_t count,
                                                           aerial_direction sun,
                                                           const aerial_estimate_options* options,
                                                           aerial_estimate_result* result);

/* Airlight I∞,c: a robust high percentile (percentile ∈ (0,100], default use 95), per channel, of
 * the sky pixels in the band between elevation 0 and band_rad above the horizon, linear RGB. Reads
 * 1024 pixels at random directions of the band (deterministic). NO_DATA when the band is not in view. */
AERIAL_API aerial_status aerial_airlight_estimate(const aerial_image_view* sky,
                                                  const aerial_projection* projection,
                                                  double band_rad, double percentile,
                                                  double airlight_rgb[3]);

/* Per-azimuth airlight ring for aerial_render_options.airlight_ring_rgb: ring_count sectors, sector
 * k centred at azimuth 2πk/ring_count, each the percentile of its part of the horizon band (sectors
 * the frame does not show get the overall value). ring_rgb: ring_count×3 floats, linear. */
AERIAL_API aerial_status aerial_airlight_ring_estimate(const aerial_image_view* sky,
                                                       const aerial_projection* projection,
                                                       double band_rad, double percentile,
                                                       int64_t ring_count, float* ring_rgb);

/* Occluder mask of a whole-sky camera (core/estimate/sky_mask.hpp): which pixels of its frames see
 * the sky, for aerial_estimate_options.sky_mask. Not sky: outside the projection or below
 * min_elevation_rad; dark and not blue (luminance below dark_ratio times the sky's upper quartile
 * at that zenith angle, blue at most blue_ratio times max(R, G): trees, buildings, masts, the
 * housing); green (G above foliage_ratio times
 * max(R, B), linear: vegetation). Clouds are sky (the fit's RANSAC rejects them). A series of
 * frames of one camera keeps a pixel as sky when at least min_sky_fraction of them see it there,
 * so static occluders are masked and what passes over the sky is not. Occluders then grow by
 * margin_px pixels (their mixed edge pixels). */
typedef struct aerial_sky_mask_options {
  uint32_t struct_size;
  double dark_ratio;           /* ∈ [0, 1]. Default 0.2 */
  double foliage_ratio;        /* ≥ 1. Default 1.4 (the Preetham sky's greenest: 1.30) */
  double blue_ratio;           /* ≥ 1: a dark pixel whose B is above this times max(R, G) is still
                                  sky (the deep blue opposite the sun). Default 1.1 */
  double min_sky_fraction;     /* ∈ (0, 1]. Default 0.5 */
  int32_t margin_px;           /* ∈ [0, 64]. Default 2 */
  double min_elevation_rad;    /* Default 0 (the horizon) */
  double luminance_weights[3]; /* Y row of the camera RGB→XYZ matrix. Default Rec.709 */
} aerial_sky_mask_options;

AERIAL_API aerial_status aerial_sky_mask_options_defaults(aerial_sky_mask_options* options);

/* frames: frame_count (≥ 1) colour sky frames, as aerial_turbidity_estimate takes them, of one
 * camera, all of the projection's size. mask: an R8 view of that size, written 255 (sky) or 0.
 * options NULL = defaults. Reads every pixel of every frame. */
AERIAL_API aerial_status aerial_sky_mask_compute(const aerial_image_view* frames, int64_t frame_count,
                                                 const aerial_projection* projection,
                                                 const aerial_sky_mask_options* options,
                                                 aerial_image_view* mask);

/* ---------------------------------------------------------------------------------------------- */
/* Video: the turbidity tracker and frame sources                                                  */
/* ---------------------------------------------------------------------------------------------- */

/* Tracks T over a video (core/estimate/turbidity_tracker.hpp). Per frame it fuses the estimate into
 * a scalar Kalman filter (T as a random walk), skips re-estimation while a fixed set of probe
 * pixels and the sun are unchanged, and says when the attenuation LUT must be refilled: only when
 * Γ at the filtered T differs from Γ at the LUT's T by more than lut_tolerance somewhere in
 * [0, lut_max_distance_m]. One thread at a time: a call on a tracker while another runs on it
 * returns AERIAL_ERROR_BUSY. */
typedef struct aerial_tracker aerial_tracker;

typedef struct aerial_tracker_options {
  uint32_t struct_size;
  double process_noise_per_sqrt_s; /* σ of T's drift after 1 s. Default 0.02 */
  double measurement_sigma_min;    /* floor on a frame's σ_T. Default 0.01 */
  double sky_change_threshold;     /* mean relative |ΔY| of the probes that counts as a change.
                                      Default 0.01 */
  int64_t probe_count;             /* probe pixels. Default 64 */
  double sun_change_rad;           /* re-estimate when the sun moved more. Default 0.25° */
  double max_skip_s;               /* re-estimate at least this often. Default 30 */
  double lut_tolerance;            /* Default 1/1024 */
  double lut_max_distance_m;       /* Default 100000 */
  double observer_height_m;        /* atmosphere of the LUT test. Default 0 */
  int32_t scattering_model;        /* aerial_scattering_model. Default MORALES2014 */
  double reset_sigma;              /* a measurement this many σ from the state is held, not
                                      fused; the next one, if it agrees with it within this many
                                      σ, restarts the filter there (one bad frame never moves the
                                      state; a real change costs one frame). Default 6 */
  /* --- appended for the frame flow (a shorter struct_size reads as the defaults) --- */
  double airlight_time_constant_s; /* τ (s) of the airlight filter, per channel:
                                      A += (1 − exp(−Δt/τ))·(A_measured − A); 0 = no smoothing.
                                      Default 1 */
  double airlight_outlier_ratio;   /* > 1: a measured airlight whose luminance is more than this
                                      times (or less than 1/this of) the filtered one is not fused;
                                      a second one in a row that agrees with it restarts the filter
                                      there (a real change). Default 4 */
  /* --- appended for camera profiles (a shorter struct_size reads as NULL) --- */
  const aerial_camera_profile* camera_profile; /* the profile of frames whose estimate options
                                      carry none (and its geometry for a NULL projection); copied
                                      at create. NULL (the defaults): none */
} aerial_tracker_options;

AERIAL_API aerial_status aerial_tracker_options_defaults(aerial_tracker_options* options);

/* The tracker copies the context's camera response (the context may be destroyed afterwards).
 * options may be NULL (defaults). */
AERIAL_API aerial_status aerial_tracker_create(const aerial_context* context,
                                               const aerial_tracker_options* options,
                                               aerial_tracker** tracker);
/* NULL is allowed (AERIAL_OK). While a call on the tracker runs on another thread,
 * AERIAL_ERROR_BUSY and the tracker is not destroyed. */
AERIAL_API aerial_status aerial_tracker_destroy(aerial_tracker* tracker);

typedef struct aerial_tracker_result {
  uint32_t struct_size;
  double turbidity;        /* filtered attenuation_turbidity (Kalman) */
  double turbidity_sigma;  /* filtered 1σ */
  int32_t estimated;       /* 1 if this frame was estimated (0: skipped, or no usable sky) */
  int32_t sky_changed;     /* 1 if the probes changed (always 1 on the first frame) */
  int32_t lut_rebuilt;     /* 1 if lut_turbidity changed: refill the texture with it */
  double lut_turbidity;    /* the T the LUT should hold */
  double attenuation_turbidity;       /* filtered attenuation T (the filter runs on the estimates'
                                         attenuation_turbidity; `turbidity` above is the same) */
  double attenuation_turbidity_sigma; /* its filtered 1σ */
  int32_t sky_model;       /* aerial_sky_model of the estimate the filter last took */
  int32_t airlight_valid;  /* 1 once a frame's horizon band was measured (airlight_rgb set) */
  double airlight_rgb[3];  /* filtered airlight I∞,c for aerial_render_options.airlight_rgb: linear
                              RGB in the frame's scale, as aerial_estimate_result.airlight_rgb
                              (8-bit frames 0–1). Measured on every frame with a usable sky (skipped
                              frames too), filtered with airlight_time_constant_s, held on frames
                              without a usable sky; outliers are not fused (airlight_outlier_ratio).
                              0 while airlight_valid is 0 */
  /* --- appended after 1.0 (a 1.0 struct_size is accepted and written up to airlight_rgb) --- */
  int32_t measurement_held;  /* 1: this frame's estimate jumped beyond reset_sigma and was held,
                                not fused (turbidity is the state before it) */
  int32_t filter_restarted;  /* 1: a held jump was confirmed by this frame: the filter restarted */
} aerial_tracker_result;

AERIAL_API aerial_status aerial_tracker_result_defaults(aerial_tracker_result* result);

/* Feed one frame taken at time_s (seconds, non-decreasing). options: as for
 * aerial_turbidity_estimate (NULL = defaults). AERIAL_ERROR_NO_DATA until a first frame with a
 * usable sky; later frames without one are reported as not estimated. estimate (NULL ok) gets this
 * frame's estimate when result->estimated is 1, else its defaults (termination FAILURE); its
 * struct_size is honoured as for aerial_turbidity_estimate. projection may be NULL when the
 * options' camera_profile (else the tracker's) has a geometry. The frame loop:
 *   aerial_tracker_update(tracker, &frame, &projection, sun, time_s, NULL, &r, NULL);
 *   aerial_tracker_atmosphere(tracker, &atmosphere);
 *   if (r.lut_rebuilt) aerial_lut_fill(context, &atmosphere, &desc, texels, capacity);
 *   render_options.airlight_rgb[c] = r.airlight_rgb[c];  (when r.airlight_valid)
 *   aerial_render_apply(context, &atmosphere, &scene, &depth, &out, &render_options, NULL); */
AERIAL_API aerial_status aerial_tracker_update(aerial_tracker* tracker, const aerial_image_view* frame,
                                               const aerial_projection* projection,
                                               aerial_direction sun, double time_s,
                                               const aerial_estimate_options* options,
                                               aerial_tracker_result* result,
                                               aerial_estimate_result* estimate);

/* The atmosphere to render through, ready for aerial_lut_fill and aerial_render_apply: turbidity =
 * the filtered attenuation T (the last result's `turbidity`, = lut_turbidity when lut_rebuilt),
 * observer_height_m and scattering_model = the tracker options'. AERIAL_ERROR_NO_DATA before the
 * first estimate (*atmosphere untouched). atmosphere->struct_size must be set
 * (aerial_atmosphere_defaults). */
AERIAL_API aerial_status aerial_tracker_atmosphere(const aerial_tracker* tracker,
                                                   aerial_atmosphere* atmosphere);

/* Frames from a video file (OpenCV videoio, in the media component libaerial_media.so, which
 * libaerial loads on first use from $AERIAL_MEDIA_MODULE when set (that file only), else from its
 * own directory as resolved when libaerial loaded, never the working directory or the loader's
 * search path; without it AERIAL_ERROR_UNSUPPORTED naming it and what failed) or an image
 * sequence given as a glob(3) pattern with *, ? or [...] (e.g. "frames/frame_*.png"; expanded and
 * sorted; image frames need no media component). A source that names an existing file is that
 * file, even when its name holds those characters ("clip[1].avi" opens clip[1].avi, never
 * clip1.avi); a pattern is a source that names no file.
 * One thread at a time: a call on a video while another runs on it returns AERIAL_ERROR_BUSY. */
typedef struct aerial_video aerial_video;

/* Frames, of an image sequence or a video file, are bounded by the context's pixel limit
 * (aerial_context_options.max_image_pixels; context NULL: AERIAL_DEFAULT_MAX_IMAGE_PIXELS): a larger
 * frame is AERIAL_ERROR_INVALID_ARGUMENT from aerial_video_read. The limit is copied: the context
 * may be destroyed first. A video file must be a regular file (AERIAL_ERROR_IO otherwise). */
AERIAL_API aerial_status aerial_video_open(const aerial_context* context, const char* source,
                                           aerial_video** video);
/* NULL is allowed (AERIAL_OK). While a call on the video runs on another thread,
 * AERIAL_ERROR_BUSY and the video is not destroyed. */
AERIAL_API aerial_status aerial_video_destroy(aerial_video* video);
/* Frames per second of a video file, 0 when unknown (image sequences). */
AERIAL_API aerial_status aerial_video_fps(const aerial_video* video, double* fps);
/* Next frame into a new *image (release it with aerial_image_destroy). *has_frame = 0 at the end
 * (*image then NULL). */
AERIAL_API aerial_status aerial_video_read(aerial_video* video, aerial_image** image,
                                           int32_t* has_frame);

/* ---------------------------------------------------------------------------------------------- */
/* Sky synthesis                                                                                   */
/* ---------------------------------------------------------------------------------------------- */

typedef struct aerial_sky_render_desc {
  uint32_t struct_size;
  double turbidity;       /* Default 2.5 */
  aerial_direction sun;   /* Default zenith 45°, azimuth 180° */
  double exposure;        /* linear RGB = exposure · XYZ→sRGB(sky XYZ in kcd/m²); (0, 1e30].
                             Default 0.05 */
  const aerial_projection* projection; /* NULL: fisheye-equidistant of the image's size */
  /* --- appended for the sky models (a shorter struct_size is accepted) --- */
  int32_t sky_model;      /* aerial_sky_model. Default PREETHAM */
  double ground_albedo;   /* Hosek–Wilkie only. Default 0.2 */
} aerial_sky_render_desc;

AERIAL_API aerial_status aerial_sky_render_desc_defaults(aerial_sky_render_desc* desc);

/* Render a sky (Preetham or Hosek–Wilkie) into image (RGB8/RGBA8/BGR8 sRGB-encoded, or RGB32F/RGBA32F linear; negative
 * out-of-gamut values clamped to 0; alpha opaque). A float image tagged sRGB is
 * AERIAL_ERROR_UNSUPPORTED (float sky texels are linear). Pixels outside the projection's domain or
 * below the horizon are black. The sun: above the horizon for Preetham (zenith < π/2); for
 * Hosek–Wilkie its domain, zenith in [0, π/2] (elevation 0, a sun on the horizon, included).
 * *luminance_max (may be NULL) gets the peak Y in cd/m². */
AERIAL_API aerial_status aerial_sky_render(const aerial_sky_render_desc* desc,
                                           aerial_image_view* image, double* luminance_max);

/* ---------------------------------------------------------------------------------------------- */
/* CPU rendering: Eq. 16, its inverse, Eq. 18                                                      */
/* ---------------------------------------------------------------------------------------------- */

typedef struct aerial_render_options {
  uint32_t struct_size;
  int32_t exact;                   /* 1: Γ per pixel from Eq. 17 (double); 0: from a cached float
                                      table (≤ 1.8e-5 from exact). Default 0 */
  int32_t thread_count;            /* 0: the context's. Default 0 */
  double airlight_rgb[3];          /* I∞,c linear (0–1 for 8-bit images), finite, ≥ 0, ≤ FLT_MAX
                                      (transfer: ≥ FLT_MIN, the source atmosphere's, and
                                      target/source ≤ 1e30). Default (1,1,1) */
  const float* airlight_ring_rgb;  /* optional: ring_count×3 linear RGB, sector k centred at
                                      azimuth 2πk/ring_count, interpolated linearly between
                                      sector centres; needs view_azimuth; apply/remove only */
  int64_t airlight_ring_count;     /* [1, 65536] with a ring, 0 without */
  const aerial_image_view* view_azimuth; /* R32F azimuth (rad, clockwise from north) of each
                                      pixel's view ray; finite where a pixel is processed */
  const aerial_image_view* mask;   /* optional R8: 0 = leave the pixel alone */
  double remove_gamma_floor;       /* [1e-6, 1]. remove(): Γ is clamped to at least this; transfer():
                                      Γ²/Γ¹ to at most 1/this. Default 0.05 */
  /* transfer() only: the destination atmosphere's airlight (the source one is airlight_rgb) */
  double target_airlight_rgb[3];
  /* --- appended for the floor check (a shorter struct_size reads as the default 0) --- */
  int32_t remove_fail_below_floor; /* 1: where the floor would clamp, fail with
                                      AERIAL_ERROR_OUT_OF_DOMAIN and write nothing. Default 0 */
} aerial_render_options;

AERIAL_API aerial_status aerial_render_options_defaults(aerial_render_options* options);

typedef struct aerial_render_report {
  uint32_t struct_size;
  int64_t pixels_processed;
  int64_t pixels_skipped;          /* no geometry, masked, nearer than skip_distance_m, outside bbox */
  double skip_distance_m;          /* below it 1 − Γ < 1/2048 in every channel: left unchanged
                                      (transfer with different airlights: 0, nothing is skipped) */
  int64_t pixels_below_floor;      /* remove()/transfer(): pixels beyond the distance where the
                                      floor clamps */
  /* --- appended for the float range (a shorter struct_size is accepted, not written) --- */
  int64_t pixels_overflowed;       /* remove()/transfer() on float images: pixels with a channel
                                      whose result exceeds FLT_MAX, written as FLT_MAX (the call
                                      succeeds and aerial_last_error() says how many) */
} aerial_render_report;

/* Zero a report and set its struct_size (a report passed to the calls below needs it). */
AERIAL_API aerial_status aerial_render_report_defaults(aerial_render_report* report);

/* Common to aerial_render_apply, aerial_render_remove, aerial_render_transfer:
 *  - src: RGB8/RGBA8/BGR8 (sRGB: decoded to linear, processed, re-encoded exactly; linear 8-bit is
 *    value/255) or RGB32F/RGBA32F (linear; sRGB float is AERIAL_ERROR_UNSUPPORTED). Alpha is untouched.
 *    Float views (and depth, view_azimuth) need data and stride_bytes that are multiples of 4.
 *  - depth: R32F metres, same size; 0 or +inf = no geometry; NaN or negative anywhere is
 *    AERIAL_ERROR_INVALID_ARGUMENT (naming the pixel) and nothing is written.
 *  - dst: same size, format and transfer as src; dst may be src (same data and stride: in place);
 *    any other overlap with src, depth, mask or view_azimuth is an error.
 *  - A pixel is processed where it has geometry, the mask is non-zero and its depth exceeds
 *    skip_distance_m; every other pixel is left bit-identical (copied into dst when dst ≠ src).
 *  - options may be NULL (defaults); report may be NULL. On failure report is untouched.
 *  - Float results stay finite: remove and transfer compute a value the float update cannot hold
 *    (I·K or I∞·K beyond FLT_MAX) again in double, so a representable result is written as it is;
 *    a result above FLT_MAX is written as FLT_MAX and counted in report->pixels_overflowed.
 *  - Thread-safe on one context; per call nothing is allocated once the atmosphere's table is
 *    cached (the context keeps the last 16 atmospheres). */

/* Eq. 16: I = I0·Γ + I∞·(1 − Γ) over src into dst. */
AERIAL_API aerial_status aerial_render_apply(const aerial_context* context,
                                             const aerial_atmosphere* atmosphere,
                                             const aerial_image_view* src,
                                             const aerial_image_view* depth, aerial_image_view* dst,
                                             const aerial_render_options* options,
                                             aerial_render_report* report);

/* Inverse Eq. 16 (haze removal): I0 = I∞ + (I − I∞)/max(Γ, remove_gamma_floor); results below 0
 * are clamped to 0. */
AERIAL_API aerial_status aerial_render_remove(const aerial_context* context,
                                              const aerial_atmosphere* atmosphere,
                                              const aerial_image_view* src,
                                              const aerial_image_view* depth, aerial_image_view* dst,
                                              const aerial_render_options* options,
                                              aerial_render_report* report);

/* Eq. 18: re-render src seen through atmosphere `from` (airlight options->airlight_rgb) as if seen
 * through `to` (airlight options->target_airlight_rgb):
 *   I = I∞² + (I − I∞¹)·(I∞²/I∞¹)·min(Γ²/Γ¹, 1/remove_gamma_floor), clamped below at 0.
 * With different airlights every geometry pixel is processed (Eq. 18 rescales even near ones). */
AERIAL_API aerial_status aerial_render_transfer(const aerial_context* context,
                                                const aerial_atmosphere* from,
                                                const aerial_atmosphere* to,
                                                const aerial_image_view* src,
                                                const aerial_image_view* depth,
                                                aerial_image_view* dst,
                                                const aerial_render_options* options,
                                                aerial_render_report* report);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* AERIAL_AERIAL_H */
/* clang-format on */
