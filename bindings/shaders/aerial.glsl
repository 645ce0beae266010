// aerial.glsl — aerial perspective (Eq. 16) with libaerial's attenuation LUTs, for GLSL 3.30+ /
// GLSL ES 3.00+. Include after your #version and precision lines (highp float is required: the
// LUT coordinates need float32).
//
// Equation numbers refer to Morales, Oishi, Ikeuchi, "Turbidity-based Aerial Perspective Rendering
// for Mixed Reality", IPSJ CVIM 2014. The texel mapping reproduces aerial_lut_fill() in
// capi/include/aerial/aerial.h exactly:
//   column i ∈ [0, W−1] holds s_i = s_max · (i / (W−1))³          ⇔ u = cbrt(s / s_max)
//   row j ∈ [0, H−1], v = j / (H−1):
//     distance-turbidity:  v = ln(1 + (T − T_min)/ε) / ln(1 + (T_max − T_min)/ε), ε = 0.25
//     distance-elevation:  v = (w(α) − w(α_min)) / (w(α_max) − w(α_min)),
//                          w(α) = sign(α)·sqrt(|α| / (π/2))  (rows dense near the horizon)
//   sampled bilinearly at ((u·(W−1) + 0.5)/W, (v·(H−1) + 0.5)/H).
// The texture holds Γ_r, Γ_g, Γ_b, 1 (RGBA32F or RGBA16F); use GL_LINEAR and GL_CLAMP_TO_EDGE.
#ifndef AERIAL_GLSL_INCLUDED
#define AERIAL_GLSL_INCLUDED

// Depth conventions, the same two macros (names and meanings) in aerial.glsl and aerial.hlsl;
// define them before the #include to override the defaults:
//   AERIAL_DEPTH_ZERO_TO_ONE  1: the inverse_projection given to aerial_view_distance() maps clip
//                               z ∈ [0, 1] (Direct3D, Vulkan, Metal, glClipControl(…, GL_ZERO_TO_ONE));
//                             0: clip z ∈ [−1, 1] (OpenGL's default, and Unity's
//                               Camera.projectionMatrix on every graphics API).
//                             Default: 0 in GLSL (OpenGL). Defined empty (`#define AERIAL_DEPTH_ZERO_TO_ONE`,
//                             the GLSL spelling of 0.1) means 1.
//   AERIAL_DEPTH_REVERSED     1: the depth buffer holds 1 at the near plane and 0 at the far one
//                               (reversed Z); the depth functions undo it, so the matrices and
//                               near/far passed stay the conventional (non-reversed) ones.
//                             Default: UNITY_REVERSED_Z where Unity defines it (Direct3D 11/12,
//                             Metal, Vulkan, consoles), else 0.
// (aerial.hlsl of 0.1 had AERIAL_DEPTH_MINUS_ONE_TO_ONE instead: it is now
// AERIAL_DEPTH_ZERO_TO_ONE 0, and defining the old name is an error.)
#ifdef AERIAL_DEPTH_MINUS_ONE_TO_ONE
#error "AERIAL_DEPTH_MINUS_ONE_TO_ONE was renamed: #define AERIAL_DEPTH_ZERO_TO_ONE 0 instead"
#endif
#ifndef AERIAL_DEPTH_ZERO_TO_ONE
#define AERIAL_DEPTH_ZERO_TO_ONE 0
#elif (0 - AERIAL_DEPTH_ZERO_TO_ONE - 1) == 1  // defined empty
#undef AERIAL_DEPTH_ZERO_TO_ONE
#define AERIAL_DEPTH_ZERO_TO_ONE 1
#endif
#ifndef AERIAL_DEPTH_REVERSED
#if defined(UNITY_REVERSED_Z)
#define AERIAL_DEPTH_REVERSED UNITY_REVERSED_Z
#else
#define AERIAL_DEPTH_REVERSED 0
#endif
#endif

// aerial_lut_layout values (aerial.h)
#define AERIAL_LUT_LAYOUT_DISTANCE 0
#define AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY 1
#define AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION 2
// AERIAL_LUT_TURBIDITY_EPSILON (aerial.h): spacing constant of the logarithmic turbidity rows
#define AERIAL_LUT_TURBIDITY_EPSILON 0.25

// Normalised LUT coordinate u ∈ [0, 1] of a distance (m), clamped to [0, max_distance_m].
float aerial_lut_distance_coord(float distance_m, float max_distance_m) {
  float x = clamp(distance_m / max_distance_m, 0.0, 1.0);
  return pow(x, 1.0 / 3.0);  // cbrt; pow(0, 1/3) = 0 is defined since the exponent is > 0
}

// Normalised row coordinate v ∈ [0, 1] of a turbidity, clamped to [turbidity_min, turbidity_max].
float aerial_lut_turbidity_coord(float turbidity, float turbidity_min, float turbidity_max) {
  float eps = AERIAL_LUT_TURBIDITY_EPSILON;
  float t = clamp(turbidity, turbidity_min, turbidity_max) - turbidity_min;
  return log(1.0 + t / eps) / log(1.0 + (turbidity_max - turbidity_min) / eps);
}

// Elevation warp of the distance-elevation rows: w(α) = sign(α)·sqrt(|α| / (π/2)), which puts
// more rows near the horizon, where Γ changes fastest with α (aerial_lut_fill).
float aerial_lut_elevation_warp(float elevation_rad) {
  float a = min(abs(elevation_rad) / 1.5707963267948966, 1.0);
  return sign(elevation_rad) * sqrt(a);
}

// Normalised row coordinate v ∈ [0, 1] of a view elevation (rad), clamped to the LUT's range.
float aerial_lut_elevation_coord(float elevation_rad, float elevation_min_rad,
                                 float elevation_max_rad) {
  float w0 = aerial_lut_elevation_warp(elevation_min_rad);
  float w1 = aerial_lut_elevation_warp(elevation_max_rad);
  float w = aerial_lut_elevation_warp(clamp(elevation_rad, elevation_min_rad, elevation_max_rad));
  return clamp((w - w0) / (w1 - w0), 0.0, 1.0);
}

// Texture coordinates to sample the LUT at for (distance, row parameter), half-texel offsets
// included (= aerial_lut_params_to_uv()).
//   lut_layout:     AERIAL_LUT_LAYOUT_DISTANCE | _DISTANCE_TURBIDITY | _DISTANCE_ELEVATION
//   lut_size:       (W, H) in texels (H = 1 for AERIAL_LUT_LAYOUT_DISTANCE)
//   max_distance_m: aerial_lut_desc.max_distance_m
//   row_range:      (turbidity_min, turbidity_max) or (elevation_min_rad, elevation_max_rad);
//                   ignored for AERIAL_LUT_LAYOUT_DISTANCE
//   row_parameter:  T (distance-turbidity) or view elevation α in rad (distance-elevation)
// v is measured from LUT row 0 (T_min / elevation min). Which v to sample, by row order
// (aerial_lut_desc.row_order, the EXR's "aerial.rowOrder"):
//   top-down file (default) read by a loader that keeps scanline 0 at v = 0 (OpenEXR, Unity), or
//     the aerial_lut_fill() buffer uploaded as is: v as returned;
//   bottom-up file (aerial lut --bottom-up) read by a loader that puts scanline 0 at v = 1
//     (three.js EXRLoader): v as returned;
//   the other two pairings (a top-down file in a bottom-up loader, a bottom-up buffer uploaded as
//     is): 1 − v (uv.y = 1.0 - uv.y), or Γ(T_min) and Γ(T_max) come out swapped.
vec2 aerial_lut_uv(float distance_m, float row_parameter, int lut_layout, vec2 lut_size,
                   float max_distance_m, vec2 row_range) {
  float u = aerial_lut_distance_coord(distance_m, max_distance_m);
  float v = 0.0;
  if (lut_layout == AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY) {
    v = aerial_lut_turbidity_coord(row_parameter, row_range.x, row_range.y);
  } else if (lut_layout == AERIAL_LUT_LAYOUT_DISTANCE_ELEVATION) {
    v = aerial_lut_elevation_coord(row_parameter, row_range.x, row_range.y);
  }
  return (vec2(u, v) * (lut_size - 1.0) + 0.5) / lut_size;
}

// Γ_c(s) for the given distance and row parameter from a bound LUT (bilinear sampler).
vec3 aerial_lut_gamma(sampler2D lut, float distance_m, float row_parameter, int lut_layout,
                      float max_distance_m, vec2 row_range) {
  vec2 size = vec2(textureSize(lut, 0));
  return texture(lut, aerial_lut_uv(distance_m, row_parameter, lut_layout, size, max_distance_m,
                                    row_range)).rgb;
}

// Eq. 16: I = I0·Γ + I∞·(1 − Γ). Colours are linear; airlight I∞ as measured on the horizon.
vec3 aerial_apply_haze(vec3 color, vec3 gamma, vec3 airlight) {
  return color * gamma + airlight * (1.0 - gamma);
}

// Inverse Eq. 16 (haze removal) as aerial_render_remove() computes it:
//   I0 = I∞ + (I − I∞) / max(Γ, gamma_floor), clamped below at 0,
// with gamma_floor = aerial_render_options.remove_gamma_floor (default 0.05): the inverse blows
// up as Γ → 0, so far pixels are only partly dehazed.
vec3 aerial_remove_haze(vec3 color, vec3 gamma, vec3 airlight, float gamma_floor) {
  vec3 g = max(gamma, vec3(gamma_floor, gamma_floor, gamma_floor));
  return max(airlight + (color - airlight) / g, vec3(0.0, 0.0, 0.0));
}

// Eye-space depth (positive distance along the view axis) from a depth-buffer value of a standard
// perspective projection with near/far planes. depth01 is the window-space depth in [0, 1]
// (0 at the near plane). The same formula holds for OpenGL (NDC z ∈ [−1, 1]) and D3D/Vulkan
// (NDC z ∈ [0, 1]) projection matrices: both give depth01 = f·(z − n) / (z·(f − n)).
// With AERIAL_DEPTH_REVERSED (reversed Z, 1 at the near plane) depth01 is flipped first: pass
// the true near and far planes.
float aerial_linear_depth(float depth01, float near_plane, float far_plane) {
#if AERIAL_DEPTH_REVERSED
  depth01 = 1.0 - depth01;
#endif
  return near_plane * far_plane / (far_plane - depth01 * (far_plane - near_plane));
}

// Linear view distance (the s of Eq. 16/17, in scene units: multiply by metres per unit) of the
// fragment at screen coordinate uv ∈ [0,1]² with depth-buffer value depth01, for any projection:
// unprojects with the inverse projection matrix (column vectors: p_view = M · p_ndc).
float aerial_view_distance(float depth01, vec2 uv, mat4 inverse_projection) {
#if AERIAL_DEPTH_REVERSED
  depth01 = 1.0 - depth01;  // the conventional depth the (non-reversed) inverse_projection expects
#endif
#if AERIAL_DEPTH_ZERO_TO_ONE
  float z_ndc = depth01;
#else
  float z_ndc = 2.0 * depth01 - 1.0;
#endif
  vec4 p = inverse_projection * vec4(2.0 * uv - 1.0, z_ndc, 1.0);
  return length(p.xyz / p.w);
}

// View distance from eye-space depth along the axis and the fragment's view ray: s = z / cos,
// where cos is the cosine between the ray and the view axis (ray_view: view-space direction).
float aerial_view_distance_from_linear_depth(float linear_depth, vec3 ray_view) {
  return linear_depth * length(ray_view) / abs(ray_view.z);
}

#endif  // AERIAL_GLSL_INCLUDED
