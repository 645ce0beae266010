// The arithmetic of the Hidden/Aerial/Haze full-screen pass (AerialHaze.shader): Eq. 16 from the
// depth buffer with Γ from the global LUT an AerialAttenuationSource publishes. Plain HLSL (no
// Unity includes) so that bindings/csharp/run_tests.sh compile-checks it with glslangValidator.
// Include aerial.hlsl first, with AERIAL_DEPTH_ZERO_TO_ONE 0: _AerialInverseProjection is the
// inverse of Unity's Camera.projectionMatrix (OpenGL convention on every graphics API), and
// UNITY_REVERSED_Z (Direct3D, Metal, Vulkan) makes aerial.hlsl flip the reversed depth.
#ifndef AERIAL_HAZE_PASS_INCLUDED
#define AERIAL_HAZE_PASS_INCLUDED

// uv: the screen position in [0, 1]², y up (Unity's Blit texcoord); raw_depth: the depth buffer
// value there; color: the linear scene colour. lut_params = _AerialLutParams (layout, max distance
// in m, row range), meters_per_unit = _AerialMetersPerUnit. Pixels without geometry (raw depth
// at the far plane) are returned unchanged, as aerial_render_apply() does.
float3 aerial_haze_pass(float3 color, float raw_depth, float2 uv, float4x4 inverse_projection,
                        Texture2D<float4> lut, SamplerState lut_sampler, float4 lut_params,
                        float3 airlight, float meters_per_unit) {
#if AERIAL_DEPTH_REVERSED
  bool no_geometry = raw_depth <= 0.0;
#else
  bool no_geometry = raw_depth >= 1.0;
#endif
  if (no_geometry) return color;
  float s = aerial_view_distance(raw_depth, uv, inverse_projection) * meters_per_unit;
  float3 g = aerial_lut_gamma(lut, lut_sampler, s, 0.0, int(lut_params.x), lut_params.y,
                              lut_params.zw);
  return aerial_apply_haze(color, g, airlight);
}

#endif  // AERIAL_HAZE_PASS_INCLUDED
