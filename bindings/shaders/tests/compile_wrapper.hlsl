// Compile check of aerial.hlsl: glslangValidator -D -e main -S frag tests/compile_wrapper.hlsl
#include "../aerial.hlsl"

Texture2D<float4> u_lut : register(t0);
SamplerState u_lut_sampler : register(s0);
cbuffer Params : register(b0) {
  float4x4 u_inverse_projection;
  float3 u_color;
  float u_pad0;
  float3 u_airlight;
  float u_pad1;
};

float4 main(float4 position : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
  float s = aerial_view_distance(0.5, uv, u_inverse_projection) +
            aerial_linear_depth(0.5, 0.1, 1000.0) +
            aerial_view_distance_from_linear_depth(10.0, float3(uv, -1.0));
  float3 g = aerial_lut_gamma(u_lut, u_lut_sampler, s, 3.0, AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY, 1e5,
                              float2(1.0, 20.0));
  float3 c = aerial_apply_haze(u_color, g, u_airlight);
  return float4(c + aerial_remove_haze(c, g, u_airlight, 0.05), 1.0);
}

// Shader Graph Custom Function variants (compiled as a second entry point)
float4 main_shader_graph(float4 position : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
  float2 lut_uv;
  aerial_lut_uv_float(100.0, 3.0, AERIAL_LUT_LAYOUT_DISTANCE_TURBIDITY, float2(256.0, 64.0), 1e5,
                      float2(1.0, 20.0), lut_uv);
  float s, z, s2;
  aerial_view_distance_float(0.5, uv, u_inverse_projection, s);
  aerial_linear_depth_float(0.5, 0.1, 1000.0, z);
  aerial_view_distance_from_linear_depth_float(z, float3(uv, -1.0), s2);
  float3 g = u_lut.SampleLevel(u_lut_sampler, lut_uv, 0).rgb;
  float3 hazy, clear;
  aerial_apply_haze_float(u_color, g, u_airlight, hazy);
  aerial_remove_haze_float(hazy, g, u_airlight, 0.05, clear);
  return float4(clear + s + s2, 1.0);
}
