// Skies rendered through the C ABI for the tests (TrackerTests, FrameFlowTests): one definition.
using System;
using System.Runtime.InteropServices;

namespace Aerial.Tests
{
    static class TestSkies
    {
        /// <summary>A size×size linear RGB32F sky (aerial_sky_render's default projection).</summary>
        public static float[] Render(int size, Direction sun, double turbidity,
                                     SkyModel model = SkyModel.Preetham)
        {
            var px = new float[size * size * 3];
            var pin = GCHandle.Alloc(px, GCHandleType.Pinned);
            try
            {
                var v = new ImageView { Data = pin.AddrOfPinnedObject(), Width = size, Height = size, StrideBytes = size * 12,
                                        Format = (int)PixelFormat.Rgb32F, Transfer = (int)TransferFunction.Linear };
                var d = SkyRenderDesc.Defaults();
                d.Turbidity = turbidity;
                d.Sun = sun;
                d.Model = model;
                double lmax;
                Api.Check(Native.aerial_sky_render(ref d, ref v, out lmax), "aerial_sky_render");
            }
            finally { pin.Free(); }
            return px;
        }
    }
}
