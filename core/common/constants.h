/* clang-format off */
/*
 * aerial — the numeric constants (domain bounds, defaults, result flags): facts of the core,
 * published through the C ABI.
 *
 * Core headers include this file as "core/common/constants.h" and define their constexprs from
 * these macros (core/sky/perez.hpp, core/sky/sky_model.hpp, core/render/lut.hpp,
 * core/io/image_limits.hpp, core/estimate/turbidity_estimator.hpp, estimate_quality.hpp). The build
 * copies it to <build>/generated/aerial/constants.h and installs it as <prefix>/include/aerial/
 * constants.h, where aerial.h includes it as "aerial/constants.h" (include aerial.h, not this).
 * C99, macros only: no types, no functions. This file is the one definition of each value:
 * tests/abi/single_definition_test.py fails when one of the values is typed again in core/,
 * capi/src/ or bindings/. The bindings' and shaders' copies are checked against the header by
 * bindings/python/tests/test_header_bindings.py.
 */
#ifndef AERIAL_CONSTANTS_H
#define AERIAL_CONSTANTS_H

/* Domain of the Preetham fit used here: T ∈ [AERIAL_SKY_TURBIDITY_MIN, AERIAL_SKY_TURBIDITY_MAX]
 * (below 1.7 the Perez luminance F turns negative at the zenith; see core/sky/perez.hpp),
 * view and sun above the horizon (θ < π/2). Outside it calls return AERIAL_ERROR_OUT_OF_DOMAIN. */
#define AERIAL_SKY_TURBIDITY_MIN 1.7
#define AERIAL_SKY_TURBIDITY_MAX 25.0

/* Hosek–Wilkie domain: T ∈ [AERIAL_HOSEK_TURBIDITY_MIN, AERIAL_HOSEK_TURBIDITY_MAX], ground albedo
 * ∈ [0, 1], sun elevation ∈ [0, π/2]. Outside it calls return AERIAL_ERROR_OUT_OF_DOMAIN. */
#define AERIAL_HOSEK_TURBIDITY_MIN 1.0
#define AERIAL_HOSEK_TURBIDITY_MAX 10.0
#define AERIAL_DEFAULT_GROUND_ALBEDO 0.2

/* ε of the distance-turbidity LUT rows (aerial_lut_fill in aerial.h gives the mapping). */
#define AERIAL_LUT_TURBIDITY_EPSILON 0.25

/* Default pixel limit of the image decoders, 2^27 (aerial_context_options.max_image_pixels). */
#define AERIAL_DEFAULT_MAX_IMAGE_PIXELS 134217728

/* Flags in aerial_estimate_result.flags */
#define AERIAL_ESTIMATE_RANSAC_SKIPPED 0x1u  /* auto mode: clean fit had no outliers */
#define AERIAL_ESTIMATE_RANSAC_USED 0x2u
#define AERIAL_ESTIMATE_SUN_REFINED 0x4u
#define AERIAL_ESTIMATE_AT_BOUND 0x8u        /* T ended on the domain bound */
#define AERIAL_ESTIMATE_AIRLIGHT_SET 0x10u   /* airlight_rgb was measured */
#define AERIAL_ESTIMATE_POOR_FIT 0x20u       /* do not trust T: one of the three below, or AT_BOUND */
#define AERIAL_ESTIMATE_HIGH_RESIDUAL 0x40u  /* residual_rms > options.poor_fit_residual_rms */
#define AERIAL_ESTIMATE_FEW_INLIERS 0x80u    /* inliers < poor_fit_inlier_fraction of the fitted */
#define AERIAL_ESTIMATE_SUN_MOVED 0x100u     /* the refined sun is > poor_fit_sun_moved_rad away */
/* The sky has no usable structure (POOR_FIT is set too): fewer than 4 distinct directions per
 * fitted parameter (T, scale, + the sun's angles when refined), a log-luminance spread within 2σ of
 * the samples' noise (uniform sky), neighbouring directions differing as much as any two
 * (per-pixel noise), or σ_T not finite / wider than the bounds. Then turbidity_sigma =
 * attenuation_turbidity_sigma = +inf, termination = NO_CONVERGENCE, the status stays OK and
 * aerial_last_error() gives the reason. */
#define AERIAL_ESTIMATE_NO_STRUCTURE 0x200u
/* The camera's response exponent p (decoded value ∝ luminance^p) was fitted with T. */
#define AERIAL_ESTIMATE_RESPONSE_FITTED 0x400u
/* T and the response exponent cannot be told apart on this frame (|corr(T, p)| above
 * AERIAL_RESPONSE_SEPARABLE_CORRELATION, or p on a bound of its range): POOR_FIT is set too. */
#define AERIAL_ESTIMATE_NOT_SEPARABLE 0x800u
/* T lies within one σ_T of a bound of the fitted range: POOR_FIT is set too. */
#define AERIAL_ESTIMATE_NEAR_BOUND 0x1000u
/* The sky's structure points to another sun: a sun at least poor_fit_sun_moved_rad from the one
 * fitted explains the samples with less than AERIAL_SUN_MISMATCH_COST_RATIO of its mean squared
 * residual (a sun given 180° off, a misread projection or north). POOR_FIT is set too. */
#define AERIAL_ESTIMATE_SUN_MISMATCH 0x2000u

/* |corr(T, p)| above which T and the response exponent are not separable: the variance of T is
 * then at least 1/(1 − 0.9²) ≈ 5.3 times what it would be with p known. */
#define AERIAL_RESPONSE_SEPARABLE_CORRELATION 0.9
/* A far sun must halve the mean squared log residual to count: a right sun on a real sky leaves
 * residuals (clouds, haze layers, the model's 10–20 % misfit) that no other sun halves. */
#define AERIAL_SUN_MISMATCH_COST_RATIO 0.5

#endif /* AERIAL_CONSTANTS_H */
