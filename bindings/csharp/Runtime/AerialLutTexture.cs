// Unity helper: the attenuation LUT of aerial_lut_fill as a Texture2D for Shaders/aerial.hlsl.
// Row 0 of the LUT is uploaded first (texture v ≈ 0), which is what aerial_lut_uv() samples.
#if UNITY_5_3_OR_NEWER
using UnityEngine;

namespace Aerial.Unity
{
    public static class AerialLutTexture
    {
        /// <summary>Fill a LUT (RGBA32F) and upload it: bilinear, clamped, linear colour space.</summary>
        public static Texture2D Create(Aerial.Context context, Aerial.LutDesc desc, Aerial.Atmosphere atmosphere)
        {
            desc.TexelFormat = (int)Aerial.TexelFormat.Rgba32F;
            float[] texels = context.LutFill(desc, atmosphere);
            int height = desc.Layout == (int)Aerial.LutLayout.Distance ? 1 : desc.Height;
            var tex = new Texture2D(desc.Width, height, TextureFormat.RGBAFloat, false, true);
            tex.filterMode = FilterMode.Bilinear;
            tex.wrapMode = TextureWrapMode.Clamp;
            tex.SetPixelData(texels, 0);
            tex.Apply(false, false);
            return tex;
        }

        /// <summary>Refill an existing texture of the same size (e.g. when the tracked T changed).</summary>
        public static void Update(Texture2D tex, Aerial.Context context, Aerial.LutDesc desc, Aerial.Atmosphere atmosphere)
        {
            desc.TexelFormat = (int)Aerial.TexelFormat.Rgba32F;
            tex.SetPixelData(context.LutFill(desc, atmosphere), 0);
            tex.Apply(false, false);
        }
    }
}
#endif
