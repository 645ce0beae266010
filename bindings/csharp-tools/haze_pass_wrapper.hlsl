// Compile check of Shaders/AerialHazePass.hlsl as AerialHaze.shader uses it (run_tests.sh:
// glslangValidator -D -V -e main -S frag -I<package>/Shaders).
#define AERIAL_DEPTH_ZERO_TO_ONE 0
#include "aerial.hlsl"
#include "AerialHazePass.hlsl"

Texture2D<float4> _MainTex : register(t0);
SamplerState sampler_MainTex : register(s0);
Texture2D<float> _CameraDepthTexture : register(t1);
SamplerState sampler_CameraDepthTexture : register(s1);
Texture2D<float4> _AerialLut : register(t2);
SamplerState sampler_AerialLut : register(s2);
cbuffer AerialHaze : register(b0) {
  float4x4 _AerialInverseProjection;
  float4 _AerialLutParams;
  float4 _AerialAirlight;
  float _AerialMetersPerUnit;
};

float4 main(float4 position : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
  float4 c = _MainTex.SampleLevel(sampler_MainTex, uv, 0);
  float d = _CameraDepthTexture.SampleLevel(sampler_CameraDepthTexture, uv, 0);
  c.rgb = aerial_haze_pass(c.rgb, d, uv, _AerialInverseProjection, _AerialLut, sampler_AerialLut,
                           _AerialLutParams, _AerialAirlight.rgb, _AerialMetersPerUnit);
  return c;
}
