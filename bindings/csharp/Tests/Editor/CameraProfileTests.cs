// Camera profiles through the C# binding (docs/camera_profile.md): load and read back, errors
// naming the file and the key, and estimation and tracking through a profile. The C ABI test
// tests/capi/camera_profile_capi_test.cpp checks the library in full; this checks the binding.
using System;
using System.IO;
using System.Runtime.InteropServices;
using NUnit.Framework;

namespace Aerial.Tests
{
    [TestFixture]
    public class CameraProfileTests
    {
        const int Size = 96;
        const double Deg = Math.PI / 180.0;
        const double Gamma = 2.2;  // the simulated camera: stored value = linear^(1/Gamma)
        // Float frames of the model sky hold T to well under 0.01 (TrackerTests); the gamma encode
        // and the profile's decode are exact inverses up to float32 rounding.
        const double FloatTTolerance = 0.01;
        static readonly Direction Sun = new Direction(40 * Deg, 135 * Deg);

        const string Json = "{\"aerial_camera_profile\": 1, \"name\": \"csharp test\", \"sensitivity\": \"srgb\", " +
                            "\"response\": {\"kind\": \"gamma\", \"exponent\": 2.2}, " +
                            "\"geometry\": {\"kind\": \"fisheye-equidistant\", \"width\": 96, \"height\": 96}}";

        [Test]
        public void ProfileReadsBack()
        {
            using (var p = CameraProfile.FromJson(Json))
            {
                var info = p.Info;
                Assert.AreEqual(1, info.Version);
                Assert.AreEqual((int)ResponseKind.Gamma, info.ResponseKind);
                Assert.AreEqual(Gamma, info.ResponseExponent);
                Assert.AreEqual(1, info.HasGeometry);
                Assert.IsTrue(double.IsNaN(info.ExposureIso));
                Assert.AreEqual("csharp test", p.Name);
                Assert.AreEqual("srgb", p.Sensitivity);
                Assert.AreEqual(96, p.GetProjection().Width);
                Assert.IsNull(p.GetResponseTable(0));
            }
            using (var t = CameraProfile.FromJson("{\"aerial_camera_profile\": 1, \"response\": {\"kind\": \"table\", " +
                                                  "\"inverse\": [[0, 0.3, 1], [0, 0.5, 1], [0, 0.7, 1]]}}"))
                Assert.AreEqual(new[] { 0.0, 0.7, 1.0 }, t.GetResponseTable(2));
        }

        [Test]
        public void ErrorsNameTheFileAndTheKey()
        {
            string path = Path.Combine(Path.GetTempPath(), "aerial_csharp_typo_profile.json");
            File.WriteAllText(path, "{\"aerial_camera_profile\": 1, \"geometry\": {\"kind\": \"pinhole\", \"wdth\": 4}}");
            var e = Assert.Throws<AerialException>(() => CameraProfile.Load(path));
            Assert.AreEqual(Status.Parse, e.Status);
            StringAssert.Contains(path + ": geometry.wdth: unknown key", e.LibraryMessage);
        }

        [Test]
        public void EstimateAndTrackThroughTheProfile()
        {
            float[] px = TestSkies.Render(Size, Sun, 3.0);
            float peak = 0;
            foreach (float v in px) peak = Math.Max(peak, v);
            for (int i = 0; i < px.Length; ++i) px[i] = (float)Math.Pow(px[i] / (1.01 * peak), 1 / Gamma);
            var pin = GCHandle.Alloc(px, GCHandleType.Pinned);
            try
            {
                var frame = new ImageView { Data = pin.AddrOfPinnedObject(), Width = Size, Height = Size, StrideBytes = Size * 12,
                                            Format = (int)PixelFormat.Rgb32F, Transfer = (int)TransferFunction.Linear };
                var o = EstimateOptions.Defaults();
                o.SampleCount = 300;
                var without = Api.EstimateTurbidity(frame, Projection.Create(Size, Size), Sun, o);
                Assert.Greater(Math.Abs(without.Result.Turbidity - 3.0), 0.3);
                using (var p = CameraProfile.FromJson(Json))
                {
                    var with = Api.EstimateTurbidity(frame, Sun, p, o);
                    Assert.AreEqual(3.0, with.Result.Turbidity, FloatTTolerance);
                    Assert.AreEqual(1.0, with.Result.ResponseExponent);
                    using (var ctx = new Context())
                    using (var tracker = new Tracker(ctx, TrackerOptions.Defaults(), p))
                    {
                        var u = tracker.UpdateWithProfileGeometry(frame, Sun, 0.0, o);
                        Assert.AreEqual(3.0, u.Result.Turbidity, FloatTTolerance);
                    }
                }
            }
            finally { pin.Free(); }
        }
    }
}
