// Unity helper: the attenuation LUT of aerial_lut_fill as a Texture2D for Shaders/aerial.hlsl.
// Row 0 of the LUT buffer is uploaded first; SetPixelData puts it at texture v ≈ 0, which is what
// aerial_lut_uv() samples (the uv it returns already has the half-texel offsets).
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
            tex.name = "aerial LUT";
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

        /// <summary>A readable Texture2D as an aerial Image, top row first (Unity stores the bottom
        /// row first): 8-bit formats as RGBA8 with the given transfer function (sRGB for colour
        /// textures, TransferFunction.Linear for "sRGB (Color Texture)" off), half/float formats as
        /// linear RGBA32F. The texture needs Read/Write enabled in its import settings.</summary>
        public static Aerial.Image ToImage(Texture2D texture, Aerial.TransferFunction transfer = Aerial.TransferFunction.Srgb)
        {
            if (texture == null) throw new System.ArgumentNullException("texture");
            if (!texture.isReadable)
                throw new System.ArgumentException("texture " + texture.name + " is not readable: enable Read/Write in its import settings", "texture");
            int w = texture.width, h = texture.height;
            bool hdr = texture.format == TextureFormat.RGBAHalf || texture.format == TextureFormat.RGBAFloat
                       || texture.format == TextureFormat.RGBHalf || texture.format == TextureFormat.RGBFloat
                       || texture.format == TextureFormat.RGB9e5Float || texture.format == TextureFormat.BC6H;
            if (hdr)
            {
                Color[] px = texture.GetPixels();
                var f = new float[w * h * 4];
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                    {
                        Color c = px[(h - 1 - y) * w + x];
                        int i = 4 * (y * w + x);
                        f[i] = c.r; f[i + 1] = c.g; f[i + 2] = c.b; f[i + 3] = c.a;
                    }
                return new Aerial.Image(f, w, h, Aerial.PixelFormat.Rgba32F);
            }
            Color32[] p32 = texture.GetPixels32();
            var b = new byte[w * h * 4];
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                {
                    Color32 c = p32[(h - 1 - y) * w + x];
                    int i = 4 * (y * w + x);
                    b[i] = c.r; b[i + 1] = c.g; b[i + 2] = c.b; b[i + 3] = c.a;
                }
            return new Aerial.Image(b, w, h, Aerial.PixelFormat.Rgba8, transfer);
        }
    }
}
