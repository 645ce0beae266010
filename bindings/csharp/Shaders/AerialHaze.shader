// Hidden/Aerial/Haze: full-screen Eq. 16 from the depth buffer (Runtime/AerialHazeBlit.cs blits
// with it in the built-in pipeline; in URP use it from a blit renderer feature, see
// Documentation~/aerial.md). Needs the camera's depth texture and an AerialAttenuationSource.
Shader "Hidden/Aerial/Haze"
{
    Properties
    {
        _MainTex ("Source", 2D) = "white" {}
    }
    SubShader
    {
        Cull Off ZWrite Off ZTest Always
        Pass
        {
            HLSLPROGRAM
            #pragma vertex vert_img
            #pragma fragment frag
            #pragma target 3.5
            #include "UnityCG.cginc"
            #define AERIAL_DEPTH_ZERO_TO_ONE 0
            #include "aerial.hlsl"
            #include "AerialHazePass.hlsl"

            Texture2D<float4> _MainTex;
            SamplerState sampler_MainTex;
            Texture2D<float> _CameraDepthTexture;
            SamplerState sampler_CameraDepthTexture;
            Texture2D<float4> _AerialLut;
            SamplerState sampler_AerialLut;   // bilinear clamp: the LUT texture's own settings
            float4 _AerialLutParams;
            float4 _AerialAirlight;
            float _AerialMetersPerUnit;
            float4x4 _AerialInverseProjection;

            float4 frag(v2f_img i) : SV_Target
            {
                float4 c = _MainTex.SampleLevel(sampler_MainTex, i.uv, 0);
                float d = _CameraDepthTexture.SampleLevel(sampler_CameraDepthTexture, i.uv, 0);
                c.rgb = aerial_haze_pass(c.rgb, d, i.uv, _AerialInverseProjection, _AerialLut,
                                         sampler_AerialLut, _AerialLutParams, _AerialAirlight.rgb,
                                         _AerialMetersPerUnit);
                return c;
            }
            ENDHLSL
        }
    }
    Fallback Off
}
