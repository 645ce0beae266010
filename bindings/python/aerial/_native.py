"""ctypes mirror of capi/include/aerial/aerial.h and the loader of libaerial.

Everything here is a 1:1 image of the public header: struct layouts, enum values and function
prototypes. Symbols are resolved lazily, at call time, so a library that does not (yet) export a
function still imports; calling that function raises SymbolNotAvailableError naming the symbol and
the library file. `has_symbol(name)` lets callers (and the tests) ask first.
"""

import ctypes
import glob
import os
import sys
import threading

from . import errors

# ------------------------------------------------------------------------------------------------
# Constants of the header (aerial.h); kept in one place.
# ------------------------------------------------------------------------------------------------
EXPECTED_ABI_VERSION = 1  # AERIAL_ABI_VERSION this binding was written against

AERIAL_OK = 0

SCATTERING_MODEL_MORALES2014 = 0
SCATTERING_MODEL_ZHAO = 1
SCATTERING_MODEL_PREETHAM1999 = 2

WEATHER_CLASS_NAMES = ("exceptionally clear", "very clear", "clear", "light haze", "haze", "fog")

SKY_TURBIDITY_MIN = 1.7
SKY_TURBIDITY_MAX = 25.0

SKY_MODEL_PREETHAM = 0
SKY_MODEL_HOSEK_WILKIE = 1
HOSEK_TURBIDITY_MIN = 1.0
HOSEK_TURBIDITY_MAX = 10.0
DEFAULT_GROUND_ALBEDO = 0.2

LUT_LAYOUT_DISTANCE = 0
LUT_LAYOUT_DISTANCE_TURBIDITY = 1
LUT_LAYOUT_DISTANCE_ELEVATION = 2
LUT_TURBIDITY_EPSILON = 0.25

TEXEL_FORMAT_RGBA32F = 0
TEXEL_FORMAT_RGBA16F = 1

PIXEL_FORMAT_RGB8 = 0
PIXEL_FORMAT_RGBA8 = 1
PIXEL_FORMAT_BGR8 = 2
PIXEL_FORMAT_RGB32F = 3
PIXEL_FORMAT_RGBA32F = 4
PIXEL_FORMAT_R32F = 5
PIXEL_FORMAT_R8 = 6

TRANSFER_FUNCTION_LINEAR = 0
TRANSFER_FUNCTION_SRGB = 1

EXR_COMPRESSION_NONE = 0
EXR_COMPRESSION_RLE = 1
EXR_COMPRESSION_ZIPS = 2
EXR_COMPRESSION_ZIP = 3
EXR_COMPRESSION_PIZ = 4

PROJECTION_KIND_FISHEYE_EQUIDISTANT = 0
PROJECTION_KIND_FISHEYE_EQUISOLID = 1
PROJECTION_KIND_EQUIRECTANGULAR = 2
PROJECTION_KIND_KANNALA_BRANDT = 3
PROJECTION_KIND_FISHEYE_POLYNOMIAL = 4
PROJECTION_KIND_PINHOLE = 5

REFINE_SUN_OFF = 0
REFINE_SUN_FULL = 1
REFINE_SUN_AZIMUTH = 2
ROBUST_MODE_AUTO = 0
ROBUST_MODE_OFF = 1
ROBUST_MODE_RANSAC = 2

RESPONSE_KIND_LINEAR = 0
RESPONSE_KIND_SRGB = 1
RESPONSE_KIND_GAMMA = 2
RESPONSE_KIND_TABLE = 3

TERMINATION_CONVERGED = 0
TERMINATION_NO_CONVERGENCE = 1
TERMINATION_FAILURE = 2

ESTIMATE_RANSAC_SKIPPED = 0x1
ESTIMATE_RANSAC_USED = 0x2
ESTIMATE_SUN_REFINED = 0x4
ESTIMATE_AT_BOUND = 0x8
ESTIMATE_AIRLIGHT_SET = 0x10
ESTIMATE_POOR_FIT = 0x20
ESTIMATE_HIGH_RESIDUAL = 0x40
ESTIMATE_FEW_INLIERS = 0x80
ESTIMATE_SUN_MOVED = 0x100
ESTIMATE_NO_STRUCTURE = 0x200
ESTIMATE_RESPONSE_FITTED = 0x400
ESTIMATE_NOT_SEPARABLE = 0x800
ESTIMATE_NEAR_BOUND = 0x1000
ESTIMATE_SUN_MISMATCH = 0x2000

RESPONSE_MODE_AUTO = 0
RESPONSE_MODE_HELD = 1
RESPONSE_MODE_FIT_EXPONENT = 2
RESPONSE_SEPARABLE_CORRELATION = 0.9
SUN_MISMATCH_COST_RATIO = 0.5

# ------------------------------------------------------------------------------------------------
# Structs (same field order and types as the header; ctypes applies the C ABI's alignment).
# ------------------------------------------------------------------------------------------------
# Integer ctypes types and their ranges. ctypes wraps out-of-range Python ints silently (2**32 + 256
# becomes 256 in an int32), so every integer crossing into C is range-checked first: struct fields by
# _Struct.__setattr__, function arguments by call()/call_value().
_INT_RANGES = {}
for _t in (ctypes.c_int8, ctypes.c_int16, ctypes.c_int32, ctypes.c_int64, ctypes.c_int,
           ctypes.c_long, ctypes.c_longlong):
    _INT_RANGES[_t] = (-(1 << (8 * ctypes.sizeof(_t) - 1)), (1 << (8 * ctypes.sizeof(_t) - 1)) - 1)
for _t in (ctypes.c_uint8, ctypes.c_uint16, ctypes.c_uint32, ctypes.c_uint64, ctypes.c_uint,
           ctypes.c_ulong, ctypes.c_ulonglong):
    _INT_RANGES[_t] = (0, (1 << (8 * ctypes.sizeof(_t))) - 1)


def check_int(value, ctype, name):
    """value as a Python int within ctype's range; OverflowError (naming `name`) outside it,
    TypeError for a non-integer (a float with a fraction, a string)."""
    lo, hi = _INT_RANGES[ctype]
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")) or value != int(value):
            raise TypeError("%s = %r: expected an integer" % (name, value))
    try:
        v = int(value)
    except (TypeError, ValueError):
        raise TypeError("%s = %r: expected an integer" % (name, value)) from None
    if v < lo or v > hi:
        raise OverflowError("%s = %d: out of range for %s [%d, %d]"
                            % (name, v, ctype.__name__, lo, hi))
    return v


class _Struct(ctypes.Structure):
    """A ctypes.Structure whose integer fields refuse out-of-range values (instead of wrapping)."""

    def __setattr__(self, key, value):
        ctype = type(self)._field_types().get(key)
        if ctype is not None and ctype in _INT_RANGES and not isinstance(value, ctypes._SimpleCData):
            value = check_int(value, ctype, key)
        super().__setattr__(key, value)

    @classmethod
    def _field_types(cls):
        ft = cls.__dict__.get("_aerial_field_types")
        if ft is None:
            ft = {f[0]: f[1] for f in cls.__dict__.get("_fields_", ())}
            setattr(cls, "_aerial_field_types", ft)
        return ft


c_double_p = ctypes.POINTER(ctypes.c_double)
c_float_p = ctypes.POINTER(ctypes.c_float)
c_int32_p = ctypes.POINTER(ctypes.c_int32)
c_int64_p = ctypes.POINTER(ctypes.c_int64)


class Atmosphere_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("turbidity", ctypes.c_double),
                ("observer_height_m", ctypes.c_double), ("scattering_model", ctypes.c_int32)]


class Direction_c(_Struct):
    _fields_ = [("zenith_rad", ctypes.c_double), ("azimuth_rad", ctypes.c_double)]


class ContextOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("wavelength_step_nm", ctypes.c_double),
                ("thread_count", ctypes.c_int32), ("max_image_pixels", ctypes.c_int64)]


class CameraInfo_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("name", ctypes.c_char * 64),
                ("source", ctypes.c_char * 192),
                ("wavelength_min_nm", ctypes.c_double), ("wavelength_max_nm", ctypes.c_double)]


class LutDesc_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("layout", ctypes.c_int32),
                ("width", ctypes.c_int32), ("height", ctypes.c_int32),
                ("texel_format", ctypes.c_int32), ("max_distance_m", ctypes.c_double),
                ("turbidity_min", ctypes.c_double), ("turbidity_max", ctypes.c_double),
                ("elevation_min_rad", ctypes.c_double), ("elevation_max_rad", ctypes.c_double),
                ("row_order", ctypes.c_int32)]


class ImageView_c(_Struct):
    _fields_ = [("data", ctypes.c_void_p), ("width", ctypes.c_int32), ("height", ctypes.c_int32),
                ("stride_bytes", ctypes.c_int64), ("format", ctypes.c_int32),
                ("transfer", ctypes.c_int32)]


class Projection_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("kind", ctypes.c_int32),
                ("width", ctypes.c_int32), ("height", ctypes.c_int32),
                ("fov_rad", ctypes.c_double), ("north_rad", ctypes.c_double),
                ("camera_matrix", ctypes.c_double * 9), ("distortion", ctypes.c_double * 4),
                ("rotation", ctypes.c_double * 9),
                # appended for the camera geometry (fisheye centre and radius, polynomial, mirror)
                ("center_offset_px", ctypes.c_double * 2), ("radius_px", ctypes.c_double),
                ("radial_polynomial", ctypes.c_double * 6), ("mirrored", ctypes.c_int32)]


class SunQuery_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("unix_time_s", ctypes.c_double),
                ("latitude_deg", ctypes.c_double), ("longitude_deg", ctypes.c_double),
                ("elevation_m", ctypes.c_double), ("pressure_mbar", ctypes.c_double),
                ("temperature_c", ctypes.c_double), ("delta_t_s", ctypes.c_double)]


class SunPosition_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("zenith_rad", ctypes.c_double),
                ("azimuth_rad", ctypes.c_double), ("apparent_zenith_rad", ctypes.c_double)]


class SunFix_c(_Struct):
    _fields_ = [("unix_time_s", ctypes.c_double), ("x", ctypes.c_double), ("y", ctypes.c_double)]


class SunFitOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("latitude_deg", ctypes.c_double),
                ("longitude_deg", ctypes.c_double), ("elevation_m", ctypes.c_double),
                ("width", ctypes.c_int32), ("height", ctypes.c_int32),
                ("max_clock_offset_h", ctypes.c_int32)]


class SunFitResult_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("clock_offset_h", ctypes.c_int32),
                ("pixels_per_rad", ctypes.c_double), ("rms_px", ctypes.c_double),
                ("rms_rad", ctypes.c_double), ("fix_count", ctypes.c_int64)]


class CameraProfileInfo_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("version", ctypes.c_int32),
                ("has_response", ctypes.c_int32), ("response_kind", ctypes.c_int32),
                ("response_exponent", ctypes.c_double), ("response_table_count", ctypes.c_int64),
                ("response_table_red", ctypes.POINTER(ctypes.c_double)),
                ("response_table_green", ctypes.POINTER(ctypes.c_double)),
                ("response_table_blue", ctypes.POINTER(ctypes.c_double)),
                ("black_level", ctypes.c_double), ("saturation_level", ctypes.c_double),
                ("has_saturation_level", ctypes.c_int32), ("has_vignetting", ctypes.c_int32),
                ("vignetting_center_px", ctypes.c_double * 2),
                ("vignetting_radius_px", ctypes.c_double),
                ("vignetting_coefficients", ctypes.c_double * 3),
                ("has_geometry", ctypes.c_int32), ("has_exposure", ctypes.c_int32),
                ("exposure_time_s", ctypes.c_double), ("exposure_iso", ctypes.c_double),
                ("exposure_f_number", ctypes.c_double)]
class SkyMaskOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("dark_ratio", ctypes.c_double),
                ("foliage_ratio", ctypes.c_double), ("blue_ratio", ctypes.c_double),
                ("min_sky_fraction", ctypes.c_double),
                ("margin_px", ctypes.c_int32), ("min_elevation_rad", ctypes.c_double),
                ("luminance_weights", ctypes.c_double * 3)]


class EstimateOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("sample_count", ctypes.c_int64),
                ("seed", ctypes.c_uint64), ("robust_mode", ctypes.c_int32),
                ("ransac_iterations", ctypes.c_int64), ("ransac_threshold", ctypes.c_double),
                ("refine_sun", ctypes.c_int32), ("min_elevation_rad", ctypes.c_double),
                ("sun_exclusion_rad", ctypes.c_double), ("saturation_level", ctypes.c_double),
                ("dark_level", ctypes.c_double), ("turbidity_min", ctypes.c_double),
                ("turbidity_max", ctypes.c_double), ("luminance_weights", ctypes.c_double * 3),
                ("sky_mask", ctypes.POINTER(ImageView_c)),
                # appended in 0.2.0
                ("sky_model", ctypes.c_int32), ("ground_albedo", ctypes.c_double),
                ("sun_search_rad", ctypes.c_double), ("circumsolar_rad", ctypes.c_double),
                ("poor_fit_residual_rms", ctypes.c_double),
                ("poor_fit_inlier_fraction", ctypes.c_double),
                ("poor_fit_sun_moved_rad", ctypes.c_double),
                # appended for the camera response
                ("response_mode", ctypes.c_int32), ("response_exponent", ctypes.c_double),
                # appended for camera profiles (aerial_camera_profile*)
                ("camera_profile", ctypes.c_void_p)]


class EstimateResult_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("turbidity", ctypes.c_double),
                ("turbidity_sigma", ctypes.c_double), ("termination", ctypes.c_int32),
                ("iterations", ctypes.c_int64), ("initial_cost", ctypes.c_double),
                ("final_cost", ctypes.c_double), ("samples_used", ctypes.c_int64),
                ("inliers", ctypes.c_int64), ("robust_used", ctypes.c_int32),
                ("flags", ctypes.c_uint32), ("sun", Direction_c),
                ("airlight_rgb", ctypes.c_double * 3),
                # appended in 0.2.0
                ("sky_model", ctypes.c_int32), ("circumsolar_excluded", ctypes.c_int64),
                ("ground_albedo", ctypes.c_double), ("attenuation_turbidity", ctypes.c_double),
                ("attenuation_turbidity_sigma", ctypes.c_double),
                ("residual_rms", ctypes.c_double), ("model_sigma", ctypes.c_double),
                # appended for the camera response and the sigma's parts
                ("response_exponent", ctypes.c_double),
                ("response_exponent_sigma", ctypes.c_double),
                ("turbidity_response_correlation", ctypes.c_double),
                ("turbidity_sigma_fit", ctypes.c_double), ("turbidity_sigma_sky", ctypes.c_double),
                ("sun_mismatch_cost_ratio", ctypes.c_double)]


class TrackerOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("process_noise_per_sqrt_s", ctypes.c_double),
                ("measurement_sigma_min", ctypes.c_double),
                ("sky_change_threshold", ctypes.c_double), ("probe_count", ctypes.c_int64),
                ("sun_change_rad", ctypes.c_double), ("max_skip_s", ctypes.c_double),
                ("lut_tolerance", ctypes.c_double), ("lut_max_distance_m", ctypes.c_double),
                ("observer_height_m", ctypes.c_double), ("scattering_model", ctypes.c_int32),
                ("reset_sigma", ctypes.c_double),
                # appended for the frame flow
                ("airlight_time_constant_s", ctypes.c_double),
                ("airlight_outlier_ratio", ctypes.c_double),
                # appended for camera profiles (aerial_camera_profile*)
                ("camera_profile", ctypes.c_void_p)]


class TrackerResult_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("turbidity", ctypes.c_double),
                ("turbidity_sigma", ctypes.c_double), ("estimated", ctypes.c_int32),
                ("sky_changed", ctypes.c_int32), ("lut_rebuilt", ctypes.c_int32),
                ("lut_turbidity", ctypes.c_double),
                ("attenuation_turbidity", ctypes.c_double),
                ("attenuation_turbidity_sigma", ctypes.c_double),
                ("sky_model", ctypes.c_int32),
                ("airlight_valid", ctypes.c_int32), ("airlight_rgb", ctypes.c_double * 3),
                # appended after 1.0
                ("measurement_held", ctypes.c_int32), ("filter_restarted", ctypes.c_int32)]


class SkyRenderDesc_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("turbidity", ctypes.c_double),
                ("sun", Direction_c), ("exposure", ctypes.c_double),
                ("projection", ctypes.POINTER(Projection_c)),
                # appended in 0.2.0
                ("sky_model", ctypes.c_int32), ("ground_albedo", ctypes.c_double)]


class RenderOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("exact", ctypes.c_int32),
                ("thread_count", ctypes.c_int32), ("airlight_rgb", ctypes.c_double * 3),
                ("airlight_ring_rgb", c_float_p), ("airlight_ring_count", ctypes.c_int64),
                ("view_azimuth", ctypes.POINTER(ImageView_c)),
                ("mask", ctypes.POINTER(ImageView_c)), ("remove_gamma_floor", ctypes.c_double),
                ("target_airlight_rgb", ctypes.c_double * 3),
                ("remove_fail_below_floor", ctypes.c_int32)]


class RenderReport_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("pixels_processed", ctypes.c_int64),
                ("pixels_skipped", ctypes.c_int64), ("skip_distance_m", ctypes.c_double),
                ("pixels_below_floor", ctypes.c_int64), ("pixels_overflowed", ctypes.c_int64)]


class ImageSaveOptions_c(_Struct):
    _fields_ = [("struct_size", ctypes.c_uint32), ("exr_compression", ctypes.c_int32),
                ("png_level", ctypes.c_int32), ("jpeg_quality", ctypes.c_int32),
                ("thread_count", ctypes.c_int32)]


P = ctypes.POINTER
_st = ctypes.c_int  # aerial_status (a C enum: int)
_ctx = ctypes.c_void_p  # aerial_context*
_str = ctypes.c_char_p
_img = ctypes.c_void_p  # aerial_image*

# name: (restype, argtypes) — every function of aerial.h.
PROTOTYPES = {
    # status, errors, version
    "aerial_status_name": (_str, [ctypes.c_int32]),
    "aerial_status_from_name": (_st, [_str, c_int32_p]),
    "aerial_last_error": (_str, []),
    "aerial_abi_version": (ctypes.c_uint32, []),
    "aerial_version_string": (_str, []),
    "aerial_version_number": (ctypes.c_uint32, []),
    # atmosphere
    "aerial_scattering_model_from_name": (_st, [_str, c_int32_p]),
    "aerial_scattering_model_name": (_str, [ctypes.c_int32]),
    "aerial_atmosphere_defaults": (_st, [P(Atmosphere_c)]),
    "aerial_atmosphere_scattering_coefficients": (_st, [P(Atmosphere_c), ctypes.c_double,
                                                        c_double_p, c_double_p]),
    "aerial_visibility_from_turbidity": (_st, [P(Atmosphere_c), c_double_p]),
    "aerial_turbidity_from_visibility": (_st, [P(Atmosphere_c), ctypes.c_double, c_double_p]),
    "aerial_atmosphere_weather_class": (_st, [P(Atmosphere_c), c_int32_p]),
    "aerial_weather_class_name": (_str, [ctypes.c_int32]),
    "aerial_weather_class_from_name": (_st, [_str, c_int32_p]),
    # sky model
    "aerial_sky_luminance_ratio": (_st, [ctypes.c_double, Direction_c, Direction_c, Direction_c,
                                         c_double_p]),
    "aerial_sky_xyY": (_st, [ctypes.c_double, Direction_c, Direction_c, c_double_p]),
    "aerial_sky_zenith_xyY": (_st, [ctypes.c_double, ctypes.c_double, c_double_p]),
    "aerial_sky_model_name": (_str, [ctypes.c_int32]),
    "aerial_sky_model_from_name": (_st, [_str, c_int32_p]),
    "aerial_sky_hosek_wilkie_xyz": (_st, [ctypes.c_double, ctypes.c_double, ctypes.c_double,
                                          ctypes.c_double, ctypes.c_double, c_double_p]),
    "aerial_attenuation_turbidity_from_hosek_wilkie": (_st, [ctypes.c_double, ctypes.c_double,
                                                           ctypes.c_double, c_double_p]),
    # context and cameras
    "aerial_context_options_defaults": (_st, [P(ContextOptions_c)]),
    "aerial_context_create": (_st, [P(ContextOptions_c), P(_ctx)]),
    "aerial_context_destroy": (_st, [_ctx]),
    "aerial_context_set_camera": (_st, [_ctx, _str]),
    "aerial_context_set_camera_sensitivity": (_st, [_ctx, c_double_p, c_double_p, ctypes.c_int64,
                                                    _str]),
    "aerial_context_load_camera_csv": (_st, [_ctx, _str]),
    "aerial_context_camera_name": (_st, [_ctx, ctypes.c_char_p, ctypes.c_int32]),
    "aerial_camera_count": (_st, [c_int64_p]),
    "aerial_camera_describe": (_st, [ctypes.c_int64, P(CameraInfo_c)]),
    # attenuation and LUTs
    "aerial_attenuation_compute": (_st, [_ctx, P(Atmosphere_c), ctypes.c_double, c_double_p,
                                         ctypes.c_int64, c_double_p]),
    "aerial_attenuation_compute_reference": (_st, [_ctx, P(Atmosphere_c), ctypes.c_double,
                                                   c_double_p, ctypes.c_int64, c_double_p]),
    "aerial_lut_layout_from_name": (_st, [_str, c_int32_p]),
    "aerial_lut_layout_name": (_str, [ctypes.c_int32]),
    "aerial_texel_format_name": (_str, [ctypes.c_int32]),
    "aerial_texel_format_from_name": (_st, [_str, c_int32_p]),
    "aerial_lut_row_order_name": (_str, [ctypes.c_int32]),
    "aerial_lut_row_order_from_name": (_st, [_str, c_int32_p]),
    "aerial_lut_desc_defaults": (_st, [P(LutDesc_c)]),
    "aerial_lut_size_bytes": (_st, [P(LutDesc_c), P(ctypes.c_uint64)]),
    "aerial_lut_fill": (_st, [_ctx, P(Atmosphere_c), P(LutDesc_c), ctypes.c_void_p,
                              ctypes.c_uint64]),
    "aerial_lut_texel_to_params": (_st, [P(LutDesc_c), ctypes.c_double, ctypes.c_double,
                                         c_double_p, c_double_p]),
    "aerial_lut_params_to_uv": (_st, [P(LutDesc_c), ctypes.c_double, ctypes.c_double,
                                      c_double_p, c_double_p]),
    "aerial_lut_write_exr": (_st, [P(LutDesc_c), ctypes.c_void_p, _str]),
    # images
    "aerial_pixel_format_name": (_str, [ctypes.c_int32]),
    "aerial_pixel_format_from_name": (_st, [_str, c_int32_p]),
    "aerial_transfer_function_name": (_str, [ctypes.c_int32]),
    "aerial_transfer_function_from_name": (_st, [_str, c_int32_p]),
    "aerial_pixel_format_bytes": (ctypes.c_int32, [ctypes.c_int32]),
    "aerial_image_create": (_st, [ctypes.c_int32, ctypes.c_int32, ctypes.c_int32, ctypes.c_int32,
                                  P(_img)]),
    "aerial_image_load": (_st, [_ctx, _str, P(_img)]),
    "aerial_image_borrow": (_st, [_img, P(ImageView_c)]),
    "aerial_image_destroy": (_st, [_img]),
    "aerial_exr_compression_name": (_str, [ctypes.c_int32]),
    "aerial_exr_compression_from_name": (_st, [_str, c_int32_p]),
    "aerial_image_save_options_defaults": (_st, [P(ImageSaveOptions_c)]),
    "aerial_image_save": (_st, [_str, P(ImageView_c), P(ImageSaveOptions_c)]),
    "aerial_context_max_image_pixels": (_st, [_ctx, P(ctypes.c_int64)]),
    # camera capture (libcamera)
    "aerial_capture_available": (ctypes.c_int32, []),
    "aerial_capture_camera_count": (_st, [c_int64_p]),
    "aerial_capture_camera_id": (_st, [ctypes.c_int64, ctypes.c_char_p, ctypes.c_int32]),
    "aerial_capture_frame": (_st, [ctypes.c_int64, ctypes.c_int32, P(_img)]),
    # projections
    "aerial_projection_kind_from_name": (_st, [_str, c_int32_p]),
    "aerial_projection_kind_name": (_str, [ctypes.c_int32]),
    "aerial_projection_defaults": (_st, [P(Projection_c)]),
    "aerial_projection_load_calibration": (_st, [P(Projection_c), _str]),
    "aerial_projection_pixel_to_direction": (_st, [P(Projection_c), ctypes.c_double,
                                                   ctypes.c_double, P(Direction_c), c_int32_p]),
    "aerial_projection_direction_to_pixel": (_st, [P(Projection_c), Direction_c, c_double_p,
                                                   c_double_p, c_int32_p]),
    # camera profiles
    "aerial_response_kind_name": (_str, [ctypes.c_int32]),
    "aerial_response_kind_from_name": (_st, [_str, c_int32_p]),
    "aerial_camera_profile_load": (_st, [_ctx, _str, P(ctypes.c_void_p)]),
    "aerial_camera_profile_from_json": (_st, [ctypes.c_char_p, ctypes.c_int64,
                                              P(ctypes.c_void_p)]),
    "aerial_camera_profile_destroy": (_st, [ctypes.c_void_p]),
    "aerial_camera_profile_describe": (_st, [ctypes.c_void_p, P(CameraProfileInfo_c)]),
    "aerial_camera_profile_name": (_st, [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int32]),
    "aerial_camera_profile_sensitivity": (_st, [ctypes.c_void_p, ctypes.c_char_p,
                                                ctypes.c_int32]),
    "aerial_camera_profile_projection": (_st, [ctypes.c_void_p, P(Projection_c)]),
    "aerial_camera_profile_linear_rgb": (_st, [ctypes.c_void_p, P(ImageView_c), ctypes.c_int64,
                                               ctypes.c_int64, c_double_p, c_int32_p]),
    # sun
    "aerial_sun_query_defaults": (_st, [P(SunQuery_c)]),
    "aerial_sun_position_compute": (_st, [P(SunQuery_c), P(SunPosition_c)]),
    "aerial_sun_position_defaults": (_st, [P(SunPosition_c)]),
    "aerial_utc_parse": (_st, [_str, c_double_p]),
    "aerial_sun_fit_options_defaults": (_st, [P(SunFitOptions_c)]),
    "aerial_sun_fit_result_defaults": (_st, [P(SunFitResult_c)]),
    "aerial_projection_fit_to_sun": (_st, [P(SunFix_c), ctypes.c_int64, P(SunFitOptions_c),
                                           P(Projection_c), P(SunFitResult_c)]),
    "aerial_sun_detect": (_st, [P(ImageView_c), P(Projection_c), P(Direction_c), c_double_p]),
    # estimation
    "aerial_robust_mode_name": (_str, [ctypes.c_int32]),
    "aerial_robust_mode_from_name": (_st, [_str, c_int32_p]),
    "aerial_termination_name": (_str, [ctypes.c_int32]),
    "aerial_termination_from_name": (_st, [_str, c_int32_p]),
    "aerial_response_mode_name": (_str, [ctypes.c_int32]),
    "aerial_response_mode_from_name": (_st, [_str, c_int32_p]),
    "aerial_estimate_options_defaults": (_st, [P(EstimateOptions_c)]),
    "aerial_estimate_result_defaults": (_st, [P(EstimateResult_c)]),
    "aerial_turbidity_estimate": (_st, [P(ImageView_c), P(Projection_c), Direction_c,
                                        P(EstimateOptions_c), P(EstimateResult_c)]),
    "aerial_turbidity_estimate_samples": (_st, [P(Direction_c), c_double_p, ctypes.c_int64,
                                                Direction_c, P(EstimateOptions_c),
                                                P(EstimateResult_c)]),
    "aerial_sky_mask_options_defaults": (_st, [P(SkyMaskOptions_c)]),
    "aerial_sky_mask_compute": (_st, [P(ImageView_c), ctypes.c_int64, P(Projection_c),
                                      P(SkyMaskOptions_c), P(ImageView_c)]),
    "aerial_airlight_estimate": (_st, [P(ImageView_c), P(Projection_c), ctypes.c_double,
                                       ctypes.c_double, c_double_p]),
    "aerial_airlight_ring_estimate": (_st, [P(ImageView_c), P(Projection_c), ctypes.c_double,
                                            ctypes.c_double, ctypes.c_int64,
                                            ctypes.POINTER(ctypes.c_float)]),
    # video: the turbidity tracker and frame sources
    "aerial_tracker_options_defaults": (_st, [P(TrackerOptions_c)]),
    "aerial_tracker_create": (_st, [_ctx, P(TrackerOptions_c), P(ctypes.c_void_p)]),
    "aerial_tracker_destroy": (_st, [ctypes.c_void_p]),
    "aerial_tracker_result_defaults": (_st, [P(TrackerResult_c)]),
    "aerial_tracker_update": (_st, [ctypes.c_void_p, P(ImageView_c), P(Projection_c), Direction_c,
                                    ctypes.c_double, P(EstimateOptions_c), P(TrackerResult_c),
                                    P(EstimateResult_c)]),
    "aerial_tracker_atmosphere": (_st, [ctypes.c_void_p, P(Atmosphere_c)]),
    "aerial_video_open": (_st, [_ctx, _str, P(ctypes.c_void_p)]),
    "aerial_video_destroy": (_st, [ctypes.c_void_p]),
    "aerial_video_fps": (_st, [ctypes.c_void_p, c_double_p]),
    "aerial_video_read": (_st, [ctypes.c_void_p, P(_img), c_int32_p]),
    # sky synthesis
    "aerial_sky_render_desc_defaults": (_st, [P(SkyRenderDesc_c)]),
    "aerial_sky_render": (_st, [P(SkyRenderDesc_c), P(ImageView_c), c_double_p]),
    # CPU rendering
    "aerial_render_options_defaults": (_st, [P(RenderOptions_c)]),
    "aerial_render_report_defaults": (_st, [P(RenderReport_c)]),
    "aerial_render_apply": (_st, [_ctx, P(Atmosphere_c), P(ImageView_c), P(ImageView_c),
                           P(ImageView_c), P(RenderOptions_c), P(RenderReport_c)]),
    "aerial_render_remove": (_st, [_ctx, P(Atmosphere_c), P(ImageView_c), P(ImageView_c),
                            P(ImageView_c), P(RenderOptions_c), P(RenderReport_c)]),
    "aerial_render_transfer": (_st, [_ctx, P(Atmosphere_c), P(Atmosphere_c), P(ImageView_c),
                              P(ImageView_c), P(ImageView_c), P(RenderOptions_c),
                              P(RenderReport_c)]),
}

# ------------------------------------------------------------------------------------------------
# Locating and loading the library
# ------------------------------------------------------------------------------------------------
if sys.platform.startswith("win"):
    _LIB_PATTERNS = ("aerial.dll",)
elif sys.platform == "darwin":
    _LIB_PATTERNS = ("libaerial.dylib", "libaerial.*.dylib")
else:
    _LIB_PATTERNS = ("libaerial.so", "libaerial.so.*")

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def _libraries_in(directory):
    found = []
    for pattern in _LIB_PATTERNS:
        found.extend(glob.glob(os.path.join(directory, pattern)))
    return sorted(found, key=len)  # the unversioned name or the shortest versioned link first


def _repo_root():
    """The source tree this package sits in (the directory holding capi/include/aerial/aerial.h)."""
    d = _PACKAGE_DIR
    for _ in range(6):
        if os.path.isfile(os.path.join(d, "capi", "include", "aerial", "aerial.h")):
            return d
        parent = os.path.dirname(d)
        if parent == d:
            break
        d = parent
    return None


def _package_dirs():
    """The package's folders: this file's, then any other on the package's __path__ (an editable
    install may split the package between the source tree and site-packages)."""
    dirs = [_PACKAGE_DIR]
    pkg = sys.modules.get(__name__.rpartition(".")[0])
    for d in getattr(pkg, "__path__", None) or ():
        d = os.path.abspath(d)
        if d not in dirs:
            dirs.append(d)
    return dirs


def candidate_paths():
    """Where the loader looks, in order: $AERIAL_LIBRARY (a file or a folder; only there when set),
    the library packaged with this package (aerial/_lib/, as `pip install` puts it, then next to
    the package's files), then the repository's build*/ folders, the most recently built first."""
    candidates = []
    env = os.environ.get("AERIAL_LIBRARY")
    if env:
        candidates.extend(_libraries_in(env) if os.path.isdir(env) else [env])
        return candidates  # an explicit choice is not second-guessed
    for d in _package_dirs():
        candidates.extend(_libraries_in(os.path.join(d, "_lib")))
        candidates.extend(_libraries_in(d))
    root = _repo_root()
    if root:
        builds = []
        for d in glob.glob(os.path.join(root, "build*")):
            libs = _libraries_in(d)
            if libs:
                builds.append((max(os.path.getmtime(p) for p in libs), libs[0]))
        # the most recently built library first
        candidates.extend(p for _, p in sorted(builds, reverse=True))
    return candidates


class _Library:
    def __init__(self):
        self._lock = threading.Lock()
        self._cdll = None
        self.path = None
        self._functions = {}

    def cdll(self):
        if self._cdll is None:
            with self._lock:
                if self._cdll is None:
                    self._load()
        return self._cdll

    def _load(self):
        tried = []
        for path in candidate_paths():
            try:
                lib = ctypes.CDLL(path)
            except OSError as e:
                tried.append("%s (%s)" % (path, e))
                continue
            self.path = path
            self._cdll = lib
            self._check_abi()
            return
        raise errors.LibraryNotFoundError(
            "libaerial not found: set AERIAL_LIBRARY to the shared library, put it next to the "
            "aerial package, or build it into the repository's build*/ directory. Tried: %s"
            % (", ".join(tried) if tried else "no candidate files"))

    def _check_abi(self):
        try:
            fn = getattr(self._cdll, "aerial_abi_version")
        except AttributeError:
            return  # checked again by abi_version() when it exists
        fn.restype = ctypes.c_uint32
        fn.argtypes = []
        abi = fn()
        if abi != EXPECTED_ABI_VERSION:
            path, self._cdll = self.path, None
            raise errors.LibraryNotFoundError(
                "%s has ABI version %d; this binding needs %d" % (path, abi, EXPECTED_ABI_VERSION))

    def has(self, name):
        try:
            getattr(self.cdll(), name)
            return True
        except AttributeError:
            return False

    def function(self, name):
        fn = self._functions.get(name)
        if fn is not None:
            return fn
        restype, argtypes = PROTOTYPES[name]
        try:
            fn = getattr(self.cdll(), name)
        except AttributeError:
            raise errors.SymbolNotAvailableError(
                "%s is declared in aerial.h but not exported by %s (not implemented in this build)"
                % (name, self.path)) from None
        fn.restype = restype
        fn.argtypes = argtypes
        self._functions[name] = fn
        return fn


LIB = _Library()


def has_symbol(name: str) -> bool:
    """True when the loaded libaerial exports `name`."""
    return LIB.has(name)


def library_path() -> str:
    """The path of the loaded libaerial (loading it if needed)."""
    LIB.cdll()
    return LIB.path


def last_error() -> str:
    if not LIB.has("aerial_last_error"):
        return ""
    msg = LIB.function("aerial_last_error")()
    return msg.decode("utf-8", "replace") if msg else ""


def status_name(status: int) -> str:
    """The aerial_status enumerator's name, e.g. 'AERIAL_ERROR_IO'."""
    if LIB.has("aerial_status_name"):
        s = LIB.function("aerial_status_name")(int(status))
        if s:
            return s.decode("utf-8")
    return errors.STATUS_NAMES.get(int(status), "AERIAL_STATUS_UNKNOWN")


def _check_args(name, fn, args):
    for i, (a, t) in enumerate(zip(args, fn.argtypes or ())):
        if t in _INT_RANGES and not isinstance(a, ctypes._SimpleCData):
            check_int(a, t, "argument %d of %s" % (i + 1, name))


def call(name, *args):
    """Call an aerial_* function returning aerial_status; raise the status's exception on failure."""
    fn = LIB.function(name)
    _check_args(name, fn, args)
    status = fn(*args)
    if status != AERIAL_OK:
        raise errors.from_status(status, last_error(), function=name)
    return status


def call_value(name, *args):
    """Call a pure query (no status)."""
    fn = LIB.function(name)
    _check_args(name, fn, args)
    return fn(*args)


def defaults(struct_type, defaults_function):
    """A struct filled by its aerial_*_defaults() (which sets struct_size)."""
    s = struct_type()
    s.struct_size = ctypes.sizeof(struct_type)
    call(defaults_function, ctypes.byref(s))
    return s


def decode(s):
    return s.decode("utf-8", "replace") if s is not None else None


def encode(s, name="argument"):
    """A str/bytes/os.PathLike as the UTF-8 bytes of a C string. A NUL inside would cut the string
    short in C (a path naming another file): ValueError naming the argument."""
    if s is None:
        return None
    if isinstance(s, os.PathLike):
        s = os.fspath(s)
    if isinstance(s, (bytes, bytearray, memoryview)):
        b = bytes(s)
    else:
        b = str(s).encode("utf-8")
    if b"\0" in b:
        raise ValueError("%s = %r: contains a NUL character (a C string would end there)"
                         % (name, s))
    return b
