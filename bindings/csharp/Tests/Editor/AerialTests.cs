// NUnit 2.6 tests of the C# binding (run on Mono by bindings/csharp/run_tests.sh; the same
// attributes work under Unity's NUnit 3 test runner).
using System;
using System.Linq;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Runtime.InteropServices;
using System.Text.RegularExpressions;
using NUnit.Framework;

namespace Aerial.Tests
{
    [TestFixture]
    public class VersionAndLayoutTests
    {
        [Test]
        public void AbiAndVersion()
        {
            Assert.AreEqual(Native.ExpectedAbiVersion, Api.AbiVersion);
            StringAssert.IsMatch(@"^\d+\.\d+\.\d+$", Api.VersionString);
            Assert.AreEqual("AERIAL_ERROR_NOT_FOUND", Api.StatusName(Status.NotFound));
            Assert.AreEqual("AERIAL_ERROR_BUSY", Api.StatusName(Status.Busy));
            Assert.IsNull(Api.StatusName((Status)999));
            Assert.AreEqual(10000u, Api.VersionNumber - Api.VersionNumber % 10000u);  // 1.x.y
        }

        // Each *_defaults() writes struct_size = sizeof(the C struct) (checked by the library:
        // it rejects a smaller size): equal to Marshal.SizeOf, so every layout matches the header.
        [Test]
        public void StructSizesMatchTheCStructs()
        {
            Assert.AreEqual(Marshal.SizeOf(typeof(Atmosphere)), (int)Atmosphere.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(ContextOptions)), (int)ContextOptions.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(LutDesc)), (int)LutDesc.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(Projection)), (int)Projection.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(SunQuery)), (int)SunQuery.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(EstimateOptions)), (int)EstimateOptions.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(EstimateResult)), (int)EstimateResult.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(SkyRenderDesc)), (int)SkyRenderDesc.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(RenderOptions)), (int)RenderOptions.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(RenderReport)), (int)RenderReport.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(TrackerOptions)), (int)TrackerOptions.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(TrackerResult)), (int)TrackerResult.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(ImageSaveOptions)), (int)ImageSaveOptions.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(SunFitOptions)), (int)SunFitOptions.Defaults().StructSize);
            Assert.AreEqual(Marshal.SizeOf(typeof(SunFitResult)), (int)SunFitResult.Defaults().StructSize);
            Assert.AreEqual(32, Marshal.SizeOf(typeof(Atmosphere)));
            Assert.AreEqual(32, Marshal.SizeOf(typeof(ImageView)));
            // struct_size (4) + name[64] + source[192] = 260, padded to 264 for the doubles, + 16
            Assert.AreEqual(280, Marshal.SizeOf(typeof(CameraInfoNative)));
        }

        // Every field of every header struct at the offset and with the size the C compiler gives
        // it (tests/abi/header_model.py --layout-csv, written by run_tests.sh: the structs and
        // fields from clang's AST of aerial.h, offsets from a generated C probe; nothing listed by
        // hand), so a field in the wrong order or of the wrong type shows even where the total size
        // happens to agree, and a struct added to the header fails until it has a mirror here.
        static readonly Dictionary<string, Type> Mirrors = new Dictionary<string, Type>
        {
            { "aerial_atmosphere", typeof(Atmosphere) }, { "aerial_direction", typeof(Direction) },
            { "aerial_context_options", typeof(ContextOptions) }, { "aerial_camera_info", typeof(CameraInfoNative) },
            { "aerial_lut_desc", typeof(LutDesc) }, { "aerial_image_view", typeof(ImageView) },
            { "aerial_projection", typeof(Projection) }, { "aerial_sun_query", typeof(SunQuery) },
            { "aerial_sun_position", typeof(SunPosition) }, { "aerial_estimate_options", typeof(EstimateOptions) },
            { "aerial_estimate_result", typeof(EstimateResult) }, { "aerial_tracker_options", typeof(TrackerOptions) },
            { "aerial_tracker_result", typeof(TrackerResult) }, { "aerial_sky_render_desc", typeof(SkyRenderDesc) },
            { "aerial_render_options", typeof(RenderOptions) }, { "aerial_render_report", typeof(RenderReport) },
            { "aerial_image_save_options", typeof(ImageSaveOptions) }, { "aerial_sun_fix", typeof(SunFix) },
            { "aerial_sun_fit_options", typeof(SunFitOptions) }, { "aerial_sun_fit_result", typeof(SunFitResult) },
            { "aerial_camera_profile_info", typeof(CameraProfileInfo) },
            { "aerial_sky_mask_options", typeof(SkyMaskOptions) },
        };

        static string Pascal(string snake)
        {
            var parts = snake.Split('_');
            for (int i = 0; i < parts.Length; ++i)
                if (parts[i].Length > 0) parts[i] = char.ToUpperInvariant(parts[i][0]) + parts[i].Substring(1);
            return string.Join("", parts);
        }

        [Test]
        public void FieldOffsetsMatchTheCCompiler()
        {
            string path = Environment.GetEnvironmentVariable("AERIAL_CSHARP_LAYOUT");
            if (string.IsNullOrEmpty(path)) Assert.Ignore("AERIAL_CSHARP_LAYOUT not set (run_tests.sh sets it)");
            var inv = CultureInfo.InvariantCulture;
            var seen = new HashSet<string>();
            var fieldCount = new Dictionary<string, int>();
            foreach (var line in File.ReadAllLines(path))
            {
                var f = line.Split(',');
                if (f[0] == "struct") continue;
                Type t;
                Assert.That(Mirrors.TryGetValue(f[0], out t), "no C# mirror listed for " + f[0]);
                int offset = int.Parse(f[2], inv), size = int.Parse(f[3], inv);
                if (f[1] == "")
                {
                    Assert.AreEqual(size, Marshal.SizeOf(t), "sizeof(" + f[0] + ")");
                    seen.Add(f[0]);
                    continue;
                }
                var name = Pascal(f[1]);
                var fi = t.GetField(name);
                Assert.IsNotNull(fi, f[0] + "." + f[1] + ": no field " + t.Name + "." + name);
                Assert.AreEqual(offset, (int)Marshal.OffsetOf(t, name), "offsetof(" + f[0] + ", " + f[1] + ")");
                Assert.AreEqual(size, Marshal.SizeOf(fi.FieldType), "sizeof(" + f[0] + "." + f[1] + ")");
                int n;
                fieldCount[f[0]] = (fieldCount.TryGetValue(f[0], out n) ? n : 0) + 1;
            }
            foreach (var kv in Mirrors)
            {
                Assert.That(seen.Contains(kv.Key), kv.Key + " missing from the layout file");
                int instanceFields = kv.Value.GetFields(System.Reflection.BindingFlags.Instance | System.Reflection.BindingFlags.Public
                                                        | System.Reflection.BindingFlags.NonPublic).Length;
                Assert.AreEqual(fieldCount[kv.Key], instanceFields, kv.Key + ": C# mirror has fields the C struct lacks");
            }
        }

        [Test]
        public void DefaultsAreTheDocumentedOnes()
        {
            var a = Atmosphere.Defaults();
            Assert.AreEqual(2.0, a.Turbidity);
            Assert.AreEqual(0.0, a.ObserverHeightM);
            Assert.AreEqual((int)ScatteringModel.Morales2014, a.ScatteringModel);
            var d = LutDesc.Defaults();
            Assert.AreEqual(256, d.Width);
            Assert.AreEqual(64, d.Height);
            Assert.AreEqual(100000.0, d.MaxDistanceM);
            var o = EstimateOptions.Defaults();
            Assert.AreEqual(0.0, o.TurbidityMin, "0: the sky model's domain");
            Assert.AreEqual(0.0, o.TurbidityMax, "0: the sky model's domain");
            Assert.AreEqual(SkyModel.Preetham, o.Model);
            Assert.AreEqual(Native.DefaultGroundAlbedo, o.GroundAlbedo);
            Assert.AreEqual(25 * Math.PI / 180, o.SunSearchRad, 1e-12);
            Assert.AreEqual(10 * Math.PI / 180, o.CircumsolarRad, 1e-12);
            Assert.AreEqual(0.2, o.PoorFitResidualRms);
            Assert.AreEqual(0.5, o.PoorFitInlierFraction);
            Assert.AreEqual(20 * Math.PI / 180, o.PoorFitSunMovedRad, 1e-12);
            Assert.AreEqual(100, o.SampleCount);
            Assert.AreEqual(RefineSunMode.Off, o.RefineSunMode);
            Assert.AreEqual(new[] { 0, 1, 2 }, new[] { (int)RefineSunMode.Off, (int)RefineSunMode.Full, (int)RefineSunMode.Azimuth },
                            "AERIAL_REFINE_SUN_OFF, _FULL, _AZIMUTH");
            o.RefineSunMode = RefineSunMode.Azimuth;
            Assert.AreEqual(2, o.RefineSun);
            double lo, hi;
            o.EffectiveTurbidityBounds(out lo, out hi);
            Assert.AreEqual(new[] { Native.SkyTurbidityMin, Native.SkyTurbidityMax }, new[] { lo, hi });
            o.Model = SkyModel.HosekWilkie;
            o.EffectiveTurbidityBounds(out lo, out hi);
            Assert.AreEqual(new[] { Native.HosekTurbidityMin, Native.HosekTurbidityMax }, new[] { lo, hi });
            var sky = SkyRenderDesc.Defaults();
            Assert.AreEqual(SkyModel.Preetham, sky.Model);
            Assert.AreEqual(0.2, sky.GroundAlbedo);
            var e = EstimateResult.Defaults();
            Assert.AreEqual((int)Termination.Failure, e.Termination);
            Assert.AreEqual(0.0, TrackerResult.Defaults().AttenuationTurbidity);
        }

        [Test]
        public void BuiltInCamerasListed()
        {
            var names = Array.ConvertAll(Api.Cameras(), c => c.Name);
            CollectionAssert.Contains(names, "srgb");
            CollectionAssert.Contains(names, "canon-eos-5d-mark-ii");
            CollectionAssert.Contains(names, "nikon-d5100");
        }
    }

    [TestFixture]
    public class AttenuationTests
    {
        [Test]
        public void GammaProperties()
        {
            using (var ctx = new Context("canon-eos-5d-mark-ii"))
            {
                var s = new double[201];
                for (int i = 0; i < s.Length; ++i) s[i] = 500.0 * i;
                double[] previous = null;
                foreach (double t in new[] { 1.0, 1.8, 3.0, 6.0, 12.0, 20.0 })
                {
                    var g = ctx.Attenuation(Atmosphere.Create(t, 200.0), s);
                    Assert.AreEqual(3 * s.Length, g.Length);
                    for (int c = 0; c < 3; ++c) Assert.AreEqual(1.0, g[c], 1e-12, "Γ(0) = 1");
                    for (int i = 0; i < g.Length; ++i)
                    {
                        Assert.That(g[i] >= 0.0 && g[i] <= 1.0, "Γ in [0,1]");
                        if (i >= 3) Assert.That(g[i] <= g[i - 3] + 1e-12, "non-increasing in s");
                        if (previous != null) Assert.That(g[i] <= previous[i] + 1e-12, "non-increasing in T");
                    }
                    previous = g;
                }
            }
        }

        // A camera that sees one wavelength per channel: Γ_c(s) = exp(−β(λ_c) s), with β from the
        // library's own scattering coefficients (a homogeneous slab, Beer–Lambert).
        [Test]
        public void NarrowBandCameraIsBeerLambert()
        {
            double[] peaks = { 620.0, 550.0, 450.0 };
            var wl = new double[401];
            var rgb = new double[3 * 401];
            for (int i = 0; i < wl.Length; ++i)
            {
                wl[i] = 380.0 + i;
                for (int c = 0; c < 3; ++c) rgb[3 * i + c] = wl[i] == peaks[c] ? 1.0 : 0.0;
            }
            var atm = Atmosphere.Create(3.1, 250.0);
            var s = new[] { 0.0, 1000.0, 20000.0, 90000.0 };
            using (var ctx = new Context())
            {
                ctx.SetCameraSensitivity(wl, rgb, "narrow");
                StringAssert.Contains("narrow", ctx.CameraName);
                var g = ctx.AttenuationReference(atm, s);
                for (int c = 0; c < 3; ++c)
                {
                    double br, bm;
                    Api.ScatteringCoefficients(atm, peaks[c], out br, out bm);
                    for (int i = 0; i < s.Length; ++i)
                        Assert.AreEqual(Math.Exp(-(br + bm) * s[i]), g[3 * i + c], 1e-12);
                }
            }
        }

        // Values through P/Invoke equal the values the same library gives a C program
        // (bindings/csharp-tools/reference.c, written by run_tests.sh): bit-for-bit up to printing (%.17g).
        [Test]
        public void MatchesCReference()
        {
            string path = Environment.GetEnvironmentVariable("AERIAL_CSHARP_REFERENCE");
            if (string.IsNullOrEmpty(path)) Assert.Ignore("AERIAL_CSHARP_REFERENCE not set (run_tests.sh sets it)");
            var lines = File.ReadAllLines(path);
            Assert.That(lines.Length > 100, "reference file too short");
            var inv = CultureInfo.InvariantCulture;
            int compared = 0;
            using (var ctx = new Context())
            {
                string camera = null;
                for (int k = 1; k < lines.Length; ++k)
                {
                    var f = lines[k].Split(',');
                    if (f[4] != camera) { camera = f[4]; ctx.SetCamera(camera); }
                    var atm = Atmosphere.Create(double.Parse(f[1], inv), double.Parse(f[2], inv), (ScatteringModel)int.Parse(f[0], inv));
                    var g = ctx.Attenuation(atm, new[] { double.Parse(f[5], inv) }, double.Parse(f[3], inv));
                    for (int c = 0; c < 3; ++c)
                        Assert.AreEqual(double.Parse(f[6 + c], inv), g[c], 0.0, lines[k]);
                    ++compared;
                }
            }
            Assert.That(compared > 100);
        }

        [Test]
        public void VisibilityRoundTrip()
        {
            var atm = Atmosphere.Create(4.0);
            double v = Api.VisibilityM(atm);
            double br, bm;
            Api.ScatteringCoefficients(atm, 550.0, out br, out bm);
            Assert.AreEqual(3.912 / (br + bm), v, 1e-9 * v);
            Assert.AreEqual(4.0, Api.TurbidityFromVisibility(atm, v), 1e-7);
        }
    }

    [TestFixture]
    public class LutTests
    {
        [Test]
        public void LutSizesAndFill()
        {
            var d = LutDesc.Defaults();
            d.Layout = (int)LutLayout.DistanceTurbidity;
            d.Width = 128;
            d.Height = 16;
            Assert.AreEqual(128UL * 16 * 4 * 4, Api.LutSizeBytes(d));
            d.TexelFormat = (int)TexelFormat.Rgba16F;
            Assert.AreEqual(128UL * 16 * 4 * 2, Api.LutSizeBytes(d));
            d.TexelFormat = (int)TexelFormat.Rgba32F;
            d.Layout = (int)LutLayout.Distance;
            Assert.AreEqual(128UL * 1 * 4 * 4, Api.LutSizeBytes(d), "distance layout forces height 1");
            using (var ctx = new Context("nikon-d5100"))
            {
                var atm = Atmosphere.Create(2.5);
                var texels = ctx.LutFill(d, atm);
                Assert.AreEqual(128 * 4, texels.Length);
                // column i holds s_i = s_max (i/(W−1))³: compare with Γ(s_i) at float precision
                for (int i = 0; i < 128; i += 9)
                {
                    double s = d.MaxDistanceM * Math.Pow(i / 127.0, 3);
                    var g = ctx.Attenuation(atm, new[] { s });
                    for (int c = 0; c < 3; ++c) Assert.AreEqual(g[c], texels[4 * i + c], 2e-5, "texel " + i);
                    Assert.AreEqual(1.0f, texels[4 * i + 3]);
                }
                double u, v;
                Api.LutParamsToUv(d, d.MaxDistanceM / 8.0, 0.0, out u, out v);
                Assert.AreEqual((0.5 * 127 + 0.5) / 128.0, u, 1e-12, "u = (cbrt(1/8)(W−1) + 0.5)/W");
                Assert.AreEqual(0.5, v, 1e-12);
            }
        }

        [Test]
        public void LutBufferTooSmall()
        {
            var d = LutDesc.Defaults();
            using (var ctx = new Context())
            {
                var small = new float[d.Width * 4 - 1]; // default layout: distance, 1 row
                var e = Assert.Throws<AerialBufferTooSmallException>(() => ctx.LutFill(d, Atmosphere.Defaults(), small));
                Assert.AreEqual(Status.BufferTooSmall, e.Status);
                StringAssert.Contains("capacity", e.LibraryMessage);
            }
        }
    }

    [TestFixture]
    public class RenderAndSunTests
    {
        // Eq. 16 through aerial_render_apply on a float RGB image (pinned managed arrays as image views)
        // against I0·Γ + I∞·(1 − Γ) with Γ from Attenuation (exact per pixel: float tolerance).
        [Test]
        public void ApplyMatchesEq16()
        {
            const int w = 8, h = 4;
            var img = new float[w * h * 3];
            var depth = new float[w * h];
            var outImg = new float[w * h * 3];
            for (int i = 0; i < w * h; ++i)
            {
                depth[i] = i == 0 ? 0.0f : 200.0f * i * i;  // pixel 0: no geometry
                for (int c = 0; c < 3; ++c) img[3 * i + c] = 0.1f + 0.02f * i + 0.2f * c;
            }
            double[] airlight = { 0.8, 0.85, 0.9 };
            var atm = Atmosphere.Create(3.0);
            var pins = new[] { GCHandle.Alloc(img, GCHandleType.Pinned), GCHandle.Alloc(depth, GCHandleType.Pinned),
                               GCHandle.Alloc(outImg, GCHandleType.Pinned) };
            try
            {
                var src = new ImageView { Data = pins[0].AddrOfPinnedObject(), Width = w, Height = h, StrideBytes = w * 12, Format = (int)PixelFormat.Rgb32F };
                var dep = new ImageView { Data = pins[1].AddrOfPinnedObject(), Width = w, Height = h, StrideBytes = w * 4, Format = (int)PixelFormat.R32F };
                var dst = new ImageView { Data = pins[2].AddrOfPinnedObject(), Width = w, Height = h, StrideBytes = w * 12, Format = (int)PixelFormat.Rgb32F };
                var o = RenderOptions.Defaults();
                o.Exact = 1;
                o.SetAirlight(airlight[0], airlight[1], airlight[2]);
                var report = RenderReport.Defaults();
                using (var ctx = new Context("canon-eos-5d-mark-ii"))
                {
                    Api.Check(Native.aerial_render_apply(ctx.Handle, ref atm, ref src, ref dep, ref dst, ref o, ref report), "aerial_render_apply");
                    var s = new double[w * h];
                    for (int i = 0; i < s.Length; ++i) s[i] = depth[i];
                    var g = ctx.Attenuation(atm, s);
                    for (int i = 1; i < w * h; ++i)
                        for (int c = 0; c < 3; ++c)
                        {
                            double want = img[3 * i + c] * g[3 * i + c] + airlight[c] * (1 - g[3 * i + c]);
                            if (depth[i] > report.SkipDistanceM)
                                Assert.AreEqual(want, outImg[3 * i + c], 1e-5, "pixel " + i);
                        }
                    for (int c = 0; c < 3; ++c) Assert.AreEqual(img[c], outImg[c], "no-geometry pixel copied");
                    Assert.AreEqual((long)(w * h), report.PixelsProcessed + report.PixelsSkipped);
                }
            }
            finally { foreach (var p in pins) p.Free(); }
        }

        [Test]
        public void SunPositionIsSane()
        {
            double t;
            Api.Check(Native.aerial_utc_parse(Api.Utf8("2013-05-27T03:00:00Z", "utc"), out t), "aerial_utc_parse");
            Assert.AreEqual(1369623600.0, t);
            var q = SunQuery.Defaults();
            Assert.AreEqual(1013.25, q.PressureMbar);
            q.UnixTimeS = t;           // 12:00 JST, Tokyo: sun high in the south
            q.LatitudeDeg = 35.66;
            q.LongitudeDeg = 139.68;
            var p = Api.SunPosition(q);
            Assert.That(p.ZenithRad > 0.2 && p.ZenithRad < 0.5, "zenith " + p.ZenithRad);
            Assert.That(Math.Abs(p.AzimuthRad - Math.PI) < 0.5, "azimuth " + p.AzimuthRad);
            Assert.That(p.ApparentZenithRad <= p.ZenithRad, "refraction lifts the sun");
        }
    }

    [TestFixture]
    public class TrackerTests
    {
        const int Size = 96;
        const double Deg = Math.PI / 180.0;
        static readonly Direction Sun = new Direction(40 * Deg, 135 * Deg);
        // Float frames of the model sky carry only float32 rounding: the estimate recovers the
        // rendered T to Table 1's float accuracy, well under 0.01 (the C ABI test holds the
        // tracker to the same 0.01).
        const double FloatTTolerance = 0.01;

        static float[] Sky(double turbidity, SkyModel model = SkyModel.Preetham)
        {
            return TestSkies.Render(Size, Sun, turbidity, model);
        }

        [Test]
        public void TracksATurbidityStep()
        {
            float[] a = Sky(3.0), b = Sky(6.0);
            var frames = new[] { a, a, a, b, b, b };
            var want = new[] { true, false, false, true, false, false };
            // the step is a jump of hundreds of σ: held at frame 3, confirmed (and the LUT rebuilt) at 4
            var wantLut = new[] { true, false, false, false, true, false };
            Tracker tracker;
            using (var ctx = new Context()) tracker = new Tracker(ctx);  // keeps its own camera response
            using (tracker)
            {
                var results = new TrackerUpdate[frames.Length];
                for (int k = 0; k < frames.Length; ++k)
                {
                    results[k] = tracker.Update(frames[k], Size, Size, Sun, 0.1 * k);
                    Assert.AreEqual(want[k], results[k].IsEstimated, "estimated, frame " + k);
                    Assert.AreEqual(wantLut[k], results[k].IsLutRebuilt, "lut_rebuilt, frame " + k);
                    Assert.AreEqual(k == 3, results[k].IsMeasurementHeld, "measurement held, frame " + k);
                    Assert.AreEqual(k == 4, results[k].IsFilterRestarted, "filter restarted, frame " + k);
                    if (results[k].IsEstimated)
                    {
                        Assert.AreEqual((int)Termination.Converged, results[k].Estimate.Termination);
                        Assert.AreEqual(k < 3 ? 3.0 : 6.0, results[k].Estimate.Turbidity, FloatTTolerance, "estimate, frame " + k);
                    }
                    if (!results[k].IsLutRebuilt)
                        Assert.AreEqual(results[k - 1].LutTurbidity, results[k].LutTurbidity, "LUT kept, frame " + k);
                }
                Assert.AreEqual(3.0, results[3].Turbidity, FloatTTolerance);  // the held jump moved nothing
                Assert.AreEqual(6.0, results[5].Turbidity, FloatTTolerance);
                Assert.AreEqual(6.0, results[5].LutTurbidity, FloatTTolerance);
                var e = Assert.Throws<AerialInvalidArgumentException>(() => tracker.Update(b, Size, Size, Sun, 0.0));
                StringAssert.Contains("time_s", e.LibraryMessage);
                Assert.AreEqual("aerial_tracker_update", e.Function);
            }
            Assert.Throws<ObjectDisposedException>(() => tracker.Update(a, Size, Size, Sun, 10.0));
        }

        // The filter runs on the estimates' attenuation T: for a Hosek–Wilkie fit, the Preetham T
        // of the fitted sky over a fixed even spread of directions, i.e.
        // AttenuationTurbidityOfHosekWilkie of the estimate's own T at its sun, exactly
        // (core/estimate/attenuation_turbidity.hpp).
        [Test]
        public void TracksTheAttenuationTurbidityOfAHosekWilkieSky()
        {
            const double t = 4.0;
            var frame = Sky(t, SkyModel.HosekWilkie);
            var o = EstimateOptions.Defaults();
            o.Model = SkyModel.HosekWilkie;
            var projection = Projection.Defaults();
            projection.Width = Size;
            projection.Height = Size;
            Tracker tracker;
            using (var ctx = new Context()) tracker = new Tracker(ctx);
            using (tracker)
            {
                var pin = GCHandle.Alloc(frame, GCHandleType.Pinned);
                try
                {
                    var v = new ImageView { Data = pin.AddrOfPinnedObject(), Width = Size, Height = Size, StrideBytes = Size * 12,
                                            Format = (int)PixelFormat.Rgb32F, Transfer = (int)TransferFunction.Linear };
                    var r = tracker.Update(v, projection, Sun, 0.0, o);
                    Assert.That(r.IsEstimated);
                    Assert.AreEqual(SkyModel.HosekWilkie, r.Estimate.Model);
                    Assert.AreEqual(t, r.Estimate.Turbidity, 0.05);
                    double want = Api.AttenuationTurbidityOfHosekWilkie(r.Estimate.Turbidity, Native.DefaultGroundAlbedo,
                                                                        r.Estimate.Sun.ZenithRad);
                    Assert.AreEqual(want, r.Estimate.AttenuationTurbidity, 1e-12);
                    Assert.AreEqual(r.Turbidity, r.AttenuationTurbidity);
                    Assert.AreEqual(r.TurbiditySigma, r.AttenuationTurbiditySigma, 1e-12);
                    Assert.That(r.AttenuationTurbiditySigma > 0);
                    // first frame: the filtered value is the estimate's attenuation T
                    Assert.AreEqual(r.Estimate.AttenuationTurbidity, r.AttenuationTurbidity);
                    Assert.AreEqual(want, r.AttenuationTurbidity, 1e-12);
                    Assert.AreEqual(0, r.Estimate.GetWarnings(o, Sun).Count);
                }
                finally { pin.Free(); }
            }
        }

        [Test]
        public void BadOptionsAndMissingVideo()
        {
            var o = TrackerOptions.Defaults();
            Assert.AreEqual(64, o.ProbeCount);
            o.ProbeCount = 0;
            using (var ctx = new Context())
            {
                var e = Assert.Throws<AerialInvalidArgumentException>(() => new Tracker(ctx, o));
                StringAssert.Contains("probe_count", e.LibraryMessage);
            }
            var io = Assert.Throws<AerialIOException>(() => new Video("/nonexistent/clip.mp4"));
            StringAssert.Contains("/nonexistent/clip.mp4", io.LibraryMessage);
            var nf = Assert.Throws<AerialNotFoundException>(() => new Video("/nonexistent/*.png"));
            Assert.AreEqual(Status.NotFound, nf.Status);
        }

        [Test]
        public void PixelLimitIsPerContext()
        {
            string dir = Path.Combine(Path.GetTempPath(), "aerial-cs-limit-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                var img = new Image(30, 20, PixelFormat.Rgb32F);
                for (int i = 0; i < img.Floats.Length; ++i) img.Floats[i] = 0.25f;
                string path = Path.Combine(dir, "f_0.exr");
                img.Save(path);
                var tightOptions = ContextOptions.Defaults();
                Assert.AreEqual(1L << 27, tightOptions.MaxImagePixels);
                tightOptions.MaxImagePixels = 599;  // the file declares 600 pixels
                using (var tight = new Context(tightOptions))
                using (var roomy = new Context())
                {
                    Assert.AreEqual(599L, tight.MaxImagePixels);
                    var e = Assert.Throws<AerialInvalidArgumentException>(() => Image.Load(path, tight));
                    StringAssert.Contains("more than the limit of 599", e.LibraryMessage);
                    var loaded = Image.Load(path, roomy);
                    Assert.AreEqual(30, loaded.Width);
                    Assert.AreEqual(0.25f, loaded.Floats[0]);
                    Assert.AreEqual(30, Image.Load(path).Width);  // no context: the default limit
                    using (var video = new Video(Path.Combine(dir, "f_*.exr"), tight))
                    {
                        VideoFrame f;
                        Assert.Throws<AerialInvalidArgumentException>(() => video.Read(out f));
                    }
                }
                var bad = ContextOptions.Defaults();
                bad.MaxImagePixels = -1;
                var b = Assert.Throws<AerialInvalidArgumentException>(() => new Context(bad));
                StringAssert.Contains("max_image_pixels", b.LibraryMessage);
            }
            finally { Directory.Delete(dir, true); }
        }

        // A NUL inside a string argument would end the C string there ("a.png\0junk" loaded a.png):
        // every string marshalled to the library is refused with ArgumentException naming its
        // parameter, and nothing is loaded, written or opened.
        [Test]
        public void StringArgumentsWithANulAreRefused()
        {
            string dir = Path.Combine(Path.GetTempPath(), "aerial-cs-nul-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                string png = Path.Combine(dir, "a.png");
                var img = Image.Load(WriteTinyPng(png));
                Assert.AreEqual("path", Assert.Throws<ArgumentException>(() => Image.Load(png + "\0junk")).ParamName);
                using (var ctx = new Context())
                {
                    Assert.AreEqual("path", Assert.Throws<ArgumentException>(() => Image.Load(png + "\0junk", ctx)).ParamName);
                    Assert.AreEqual("name", Assert.Throws<ArgumentException>(() => ctx.SetCamera("cie1931\0x")).ParamName);
                    Assert.AreEqual("path", Assert.Throws<ArgumentException>(() => ctx.LoadCameraCsv(png + "\0.csv")).ParamName);
                    var e = Assert.Throws<ArgumentException>(() => new Video(png + "\0*.png", ctx));
                    Assert.AreEqual("source", e.ParamName);
                    StringAssert.Contains("NUL", e.Message);
                }
                string exr = Path.Combine(dir, "b.exr");
                Assert.AreEqual("path", Assert.Throws<ArgumentException>(() => img.Save(exr + "\0.png")).ParamName);
                Assert.That(!File.Exists(exr), "nothing written");
                Assert.AreEqual("source", Assert.Throws<ArgumentException>(() => new Video(png + "\0*.png")).ParamName);
                Assert.AreEqual("label", Assert.Throws<ArgumentException>(() => Api.Utf8("zhao\0x", "label")).ParamName);
            }
            finally { Directory.Delete(dir, true); }
        }

        static string WriteTinyPng(string path)
        {
            var px = new byte[4 * 2 * 3];
            var pin = GCHandle.Alloc(px, GCHandleType.Pinned);
            try
            {
                var v = new ImageView { Data = pin.AddrOfPinnedObject(), Width = 4, Height = 2, StrideBytes = 12,
                                        Format = (int)PixelFormat.Rgb8, Transfer = (int)TransferFunction.Srgb };
                var so = ImageSaveOptions.Defaults();
                Api.Check(Native.aerial_image_save(Api.Utf8(path, "path"), ref v, ref so), "aerial_image_save");
            }
            finally { pin.Free(); }
            return path;
        }

        [Test]
        public void VideoReadsAGlobInSortedOrder()
        {
            string dir = Path.Combine(Path.GetTempPath(), "aerial-cs-video-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                const int w = 5, h = 3;
                string[] names = { "f_2.png", "f_10.png", "f_1.png" };  // sorted: f_1, f_10, f_2
                foreach (var name in names)
                {
                    var px = new byte[w * h * 3];
                    for (int i = 0; i < px.Length; ++i) px[i] = (byte)(i + 17 * name.Length + name[2]);
                    var pin = GCHandle.Alloc(px, GCHandleType.Pinned);
                    try
                    {
                        var v = new ImageView { Data = pin.AddrOfPinnedObject(), Width = w, Height = h, StrideBytes = w * 3,
                                                Format = (int)PixelFormat.Rgb8, Transfer = (int)TransferFunction.Srgb };
                        var so = ImageSaveOptions.Defaults();
                        Api.Check(Native.aerial_image_save(Api.Utf8(Path.Combine(dir, name), "path"), ref v, ref so), "aerial_image_save");
                    }
                    finally { pin.Free(); }
                }
                var sorted = new[] { "f_1.png", "f_10.png", "f_2.png" };
                using (var video = new Video(Path.Combine(dir, "f_*.png")))
                {
                    Assert.AreEqual(0.0, video.Fps);
                    foreach (var name in sorted)
                    {
                        VideoFrame f;
                        Assert.That(video.Read(out f), "frame " + name);
                        Assert.AreEqual(w, f.Width);
                        Assert.AreEqual(h, f.Height);
                        Assert.AreEqual(PixelFormat.Rgb8, f.Format);
                        for (int i = 0; i < f.Pixels.Length; ++i)
                            Assert.AreEqual((byte)(i + 17 * name.Length + name[2]), f.Pixels[i], name + " byte " + i);
                    }
                    VideoFrame end;
                    Assert.That(!video.Read(out end) && end == null, "end of the sequence");
                }
            }
            finally { Directory.Delete(dir, true); }
        }
    }

    [TestFixture]
    public class SkyModelTests
    {
        const double Deg = Math.PI / 180.0;
        static readonly Direction Sun = new Direction(40 * Deg, 135 * Deg);

        [Test]
        public void ModelNames()
        {
            Assert.AreEqual("preetham", Api.SkyModelName(SkyModel.Preetham));
            Assert.AreEqual("hosek-wilkie", Api.SkyModelName(SkyModel.HosekWilkie));
            Assert.IsNull(Api.SkyModelName((SkyModel)7));
        }

        // docs/equations.md §6, row 1: θ = 0, γ = 0, η = 55°, T = 2, albedo 0.
        [Test]
        public void HosekWilkieCheckValue()
        {
            var xyz = Api.HosekWilkieXyz(2.0, 0.0, 55 * Deg, 0.0, 0.0);
            double[] want = { 7.38645, 7.71088, 11.8429 };
            for (int c = 0; c < 3; ++c) Assert.AreEqual(want[c], xyz[c], 5e-6 * want[c], "channel " + "XYZ"[c]);
            var e = Assert.Throws<AerialOutOfDomainException>(() => Api.HosekWilkieXyz(10.5, 0.0, 55 * Deg, 0.0, 0.0));
            StringAssert.Contains("turbidity", e.LibraryMessage);
            Assert.AreEqual("aerial_sky_hosek_wilkie_xyz", e.Function);
            StringAssert.Contains("albedo", Assert.Throws<AerialOutOfDomainException>(
                () => Api.HosekWilkieXyz(2.0, 1.5, 55 * Deg, 0.0, 0.0)).LibraryMessage);
        }

        // Samples of a Hosek–Wilkie sky (the library's own model), fitted with SkyModel.HosekWilkie.
        static void HosekSamples(double t, double albedo, out Direction[] dirs, out double[] lum)
        {
            var d = new List<Direction>();
            var y = new List<double>();
            var rng = new Random(7);
            while (d.Count < 150)
            {
                var v = new Direction(Math.Acos(Math.Cos(84 * Deg) + rng.NextDouble() * (1 - Math.Cos(84 * Deg))),
                                      rng.NextDouble() * 2 * Math.PI);
                double g = Api.AngleBetween(v, Sun);
                if (g < 12 * Deg) continue;
                d.Add(v);
                y.Add(683.0 * Api.HosekWilkieXyz(t, albedo, Math.PI / 2 - Sun.ZenithRad, v.ZenithRad, g)[1]);
            }
            dirs = d.ToArray();
            lum = y.ToArray();
        }

        [Test]
        public void UniformSkyHasNoStructure()
        {
            // 60 distinct directions of one luminance: nothing to fit.
            var dirs = new Direction[60];
            var lum = new double[60];
            for (int i = 0; i < 60; ++i)
            {
                dirs[i] = new Direction { ZenithRad = (5 + i) * Math.PI / 180, AzimuthRad = i * 0.37 };
                lum[i] = 1000.0;
            }
            var o = EstimateOptions.Defaults();
            var r = Api.EstimateTurbiditySamples(dirs, lum, Sun, o);
            Assert.That((r.Flags & EstimateFlags.NoStructure) != 0, r.Flags.ToString());
            Assert.That(r.IsPoorFit);
            Assert.That(double.IsPositiveInfinity(r.TurbiditySigma));
            Assert.That(r.Warnings.Any(w => w.StartsWith("no structure")), string.Join("; ", r.Warnings));
        }

        [Test]
        public void HosekWilkieEstimateFromSamples()
        {
            foreach (var albedo in new[] { 0.0, 0.2, 0.7 })
                foreach (var t in new[] { 1.5, 3.2, 7.0 })
                {
                    Direction[] dirs;
                    double[] lum;
                    HosekSamples(t, albedo, out dirs, out lum);
                    var o = EstimateOptions.Defaults();
                    o.Model = SkyModel.HosekWilkie;
                    o.GroundAlbedo = albedo;
                    var r = Api.EstimateTurbiditySamples(dirs, lum, Sun, o);
                    string what = string.Format(CultureInfo.InvariantCulture, "T {0} albedo {1}", t, albedo);
                    Assert.AreEqual(Termination.Converged, r.Termination, what);
                    Assert.AreEqual(SkyModel.HosekWilkie, r.SkyModel, what);
                    Assert.AreEqual(albedo, r.GroundAlbedo, what);
                    Assert.AreEqual(t, r.Turbidity, 1e-3, what);
                    Assert.That(r.ResidualRms < 1e-3, what);
                    Assert.AreEqual(dirs.Length, r.SamplesUsed, what);
                    Assert.AreEqual(0, r.CircumsolarExcluded, what);
                    Assert.IsFalse(r.IsPoorFit, what);
                    Assert.AreEqual(0, r.Warnings.Count, what);
                    // AttenuationTurbidity is the Preetham T of the noise-free Hosek–Wilkie sky (the
                    // estimate's T, albedo and final sun) over a fixed even spread of directions:
                    // AttenuationTurbidityOfHosekWilkie exactly (core/estimate/attenuation_turbidity.hpp).
                    Assert.AreEqual(Api.AttenuationTurbidityOfHosekWilkie(r.Turbidity, albedo, r.Sun.ZenithRad),
                                    r.AttenuationTurbidity, 1e-12, what);
                }
        }

        // Explicit samples of a Preetham sky (the library's aerial_sky_xyY) with the given sun 10°
        // off in azimuth (a compass error): RefineSunMode.Azimuth keeps the given zenith exactly
        // and brings the azimuth back; Full moves the zenith too.
        [Test]
        public void AzimuthRefinementKeepsTheGivenZenith()
        {
            const double t = 3.0;
            var d = new List<Direction>();
            var y = new List<double>();
            var rng = new Random(11);
            var xyY = new double[3];
            while (d.Count < 150)
            {
                var v = new Direction(Math.Acos(Math.Cos(84 * Deg) + rng.NextDouble() * (1 - Math.Cos(84 * Deg))),
                                      rng.NextDouble() * 2 * Math.PI);
                Api.Check(Native.aerial_sky_xyY(t, Sun, v, xyY), "aerial_sky_xyY");
                d.Add(v);
                y.Add(xyY[2]);
            }
            Direction[] dirs = d.ToArray();
            double[] lum = y.ToArray();
            foreach (var off in new[] { 10.0, -10.0 })
            {
                var given = new Direction(Sun.ZenithRad, Sun.AzimuthRad + off * Deg);
                var o = EstimateOptions.Defaults();
                o.RefineSunMode = RefineSunMode.Azimuth;
                var r = Api.EstimateTurbiditySamples(dirs, lum, given, o);
                string what = "azimuth off by " + off.ToString(CultureInfo.InvariantCulture) + "°";
                Assert.AreEqual(Termination.Converged, r.Termination, what);
                Assert.That((r.Flags & EstimateFlags.SunRefined) != 0, what);
                Assert.AreEqual(given.ZenithRad, r.Sun.ZenithRad, 0.0, what);  // exactly the given zenith
                Assert.AreEqual(Sun.AzimuthRad, r.Sun.AzimuthRad, 1 * Deg, what);
                Assert.AreEqual(t, r.Turbidity, 1e-3, what);
                Assert.IsFalse(r.IsPoorFit, what);
                // Off: the sun stays where it was given
                o.RefineSunMode = RefineSunMode.Off;
                var stay = Api.EstimateTurbiditySamples(dirs, lum, given, o);
                Assert.AreEqual(given, stay.Sun, what);
                Assert.That((stay.Flags & EstimateFlags.SunRefined) == 0, what);
            }
            // a given zenith 2° off too: Azimuth keeps it as given, Full brings it back
            var wrong = new Direction(Sun.ZenithRad + 2 * Deg, Sun.AzimuthRad + 10 * Deg);
            var oa = EstimateOptions.Defaults();
            oa.RefineSunMode = RefineSunMode.Azimuth;
            Assert.AreEqual(wrong.ZenithRad, Api.EstimateTurbiditySamples(dirs, lum, wrong, oa).Sun.ZenithRad, 0.0);
            oa.RefineSunMode = RefineSunMode.Full;
            var full = Api.EstimateTurbiditySamples(dirs, lum, wrong, oa);
            Assert.AreEqual(Sun.ZenithRad, full.Sun.ZenithRad, 0.1 * Deg);
            Assert.AreEqual(Sun.AzimuthRad, full.Sun.AzimuthRad, 0.1 * Deg);
            // a value outside the enum is refused by the library, naming the field
            oa.RefineSunMode = (RefineSunMode)3;
            var e = Assert.Throws<AerialInvalidArgumentException>(() => Api.EstimateTurbiditySamples(dirs, lum, Sun, oa));
            StringAssert.Contains("refine_sun", e.LibraryMessage);
        }

        [Test]
        public void PreethamFitOfHosekWilkieSamplesIsItsAttenuationTurbidity()
        {
            Direction[] dirs;
            double[] lum;
            HosekSamples(3.0, 0.2, out dirs, out lum);
            var o = EstimateOptions.Defaults();
            o.RobustMode = (int)RobustMode.Off;
            var r = Api.EstimateTurbiditySamples(dirs, lum, Sun, o);
            Assert.AreEqual(SkyModel.Preetham, r.SkyModel);
            Assert.AreEqual(r.Turbidity, r.AttenuationTurbidity);
            Assert.AreEqual(Api.AttenuationTurbidityOfHosekWilkie(3.0, 0.2, Sun.ZenithRad), r.AttenuationTurbidity, 0.1);
        }

        [Test]
        public void PoorFitWarnings()
        {
            Direction[] dirs;
            double[] lum;
            HosekSamples(2.0, 0.2, out dirs, out lum);
            var o = EstimateOptions.Defaults();
            o.Model = SkyModel.HosekWilkie;
            o.TurbidityMin = 4.0;  // the sky's T = 2 is below: T ends on the bound
            var r = Api.EstimateTurbiditySamples(dirs, lum, Sun, o);
            Assert.That(r.IsPoorFit);
            Assert.That((r.Flags & EstimateFlags.AtBound) != 0 && (r.Flags & EstimateFlags.PoorFit) != 0);
            Assert.AreEqual(4.0, r.Turbidity, 1e-9);
            Assert.That(r.Warnings.Count >= 1);
            string bound = null;
            foreach (var w in r.Warnings) if (w.Contains("bound")) bound = w;
            Assert.IsNotNull(bound, string.Join("; ", r.Warnings));
            StringAssert.Contains("T = 4.000", bound);
            StringAssert.Contains("[4, 10]", bound);
            // sun moved: a given sun 12° off, refined back, with a 5° threshold
            HosekSamples(3.0, 0.2, out dirs, out lum);
            var given = new Direction(Sun.ZenithRad, Sun.AzimuthRad + 12 * Deg / Math.Sin(Sun.ZenithRad));
            o = EstimateOptions.Defaults();
            o.Model = SkyModel.HosekWilkie;
            o.RefineSunMode = RefineSunMode.Full;
            o.PoorFitSunMovedRad = 5 * Deg;
            r = Api.EstimateTurbiditySamples(dirs, lum, given, o);
            Assert.That((r.Flags & EstimateFlags.SunMoved) != 0, r.Flags.ToString());
            string moved = null;
            foreach (var w in r.Warnings) if (w.StartsWith("sun moved")) moved = w;
            Assert.IsNotNull(moved, string.Join("; ", r.Warnings));
            StringAssert.Contains((Api.AngleBetween(r.Sun, given) / Deg).ToString("F1", CultureInfo.InvariantCulture) + "°", moved);
            Assert.AreEqual(3.0, r.Turbidity, 0.02);
        }

        [Test]
        public void BadSkyModelIsInvalidArgument()
        {
            Direction[] dirs;
            double[] lum;
            HosekSamples(2.0, 0.2, out dirs, out lum);
            var o = EstimateOptions.Defaults();
            o.SkyModel = 9;
            var e = Assert.Throws<AerialInvalidArgumentException>(() => Api.EstimateTurbiditySamples(dirs, lum, Sun, o));
            StringAssert.Contains("sky_model", e.LibraryMessage);
        }
    }

    [TestFixture]
    public class ErrorTests
    {
        [Test]
        public void UnknownCameraThrowsNotFound()
        {
            using (var ctx = new Context())
            {
                var e = Assert.Throws<AerialNotFoundException>(() => ctx.SetCamera("no-such-camera"));
                StringAssert.Contains("no-such-camera", e.LibraryMessage);
                Assert.AreEqual("aerial_context_set_camera", e.Function);
                Assert.AreEqual(e.LibraryMessage, Api.LastError());
            }
        }

        [Test]
        public void BadDistanceAndTurbidity()
        {
            using (var ctx = new Context())
            {
                var e = Assert.Throws<AerialInvalidArgumentException>(() => ctx.Attenuation(Atmosphere.Create(2.0), new[] { 1.0, double.NaN }));
                StringAssert.IsMatch("(?i)distance", e.LibraryMessage);
                var d = Assert.Throws<AerialOutOfDomainException>(() => ctx.Attenuation(Atmosphere.Create(0.5), new[] { 1.0 }));
                StringAssert.IsMatch("(?i)turbidity", d.LibraryMessage);
            }
        }

        [Test]
        public void NullPointersGiveInvalidArgument()
        {
            var s = Native.aerial_attenuation_ptr(IntPtr.Zero, IntPtr.Zero, 0.0, IntPtr.Zero, 1, IntPtr.Zero);
            Assert.AreEqual(Status.InvalidArgument, s);
            StringAssert.Contains("context", Api.LastError());
        }

        [Test]
        public void MissingCsvIsIoError()
        {
            using (var ctx = new Context())
            {
                var e = Assert.Throws<AerialIOException>(() => ctx.LoadCameraCsv("/nonexistent/camera.csv"));
                StringAssert.Contains("camera.csv", e.LibraryMessage);
            }
        }

        [Test]
        public void DisposedContextThrows()
        {
            var ctx = new Context();
            ctx.Dispose();
            ctx.Dispose();
            Assert.Throws<ObjectDisposedException>(() => ctx.SetCamera("srgb"));
        }

        [Test]
        public void BadStructSizeRejected()
        {
            var a = Atmosphere.Defaults();
            a.StructSize = 3;
            double br, bm;
            var e = Assert.Throws<AerialInvalidArgumentException>(() => Api.ScatteringCoefficients(a, 550.0, out br, out bm));
            StringAssert.Contains("struct_size", e.LibraryMessage);
        }
    }
}
