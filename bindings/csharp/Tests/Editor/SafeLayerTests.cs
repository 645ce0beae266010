// NUnit tests of the safe layer (AerialApi.cs): managed images, estimate from frames, apply /
// remove / transfer, sky render, tracker, UTF-8 strings, fixed-array accessors, the loader's
// message. No `unsafe` here: the assembly is compiled without -unsafe.
using System;
using System.IO;
using NUnit.Framework;

namespace Aerial.Tests
{
    [TestFixture]
    public class SafeLayerTests
    {
        const double Deg = Math.PI / 180.0;
        static readonly Direction Sun = new Direction(40 * Deg, 135 * Deg);

        static Image SkyImage(double t, int size = 96)
        {
            var d = SkyRenderDesc.Defaults();
            d.Turbidity = t;
            d.Sun = Sun;
            return Sky.Render(d, size, size);
        }

        [Test]
        public void ImageSaveLoadRoundTripWithAUtf8Path()
        {
            string dir = Path.Combine(Path.GetTempPath(), "aerial-cs-ü-日本-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                const int w = 7, h = 5;
                var px = new byte[w * h * 3];
                for (int i = 0; i < px.Length; ++i) px[i] = (byte)(3 * i + 1);
                string path = Path.Combine(dir, "bild-é.png");
                new Image(px, w, h, PixelFormat.Rgb8).Save(path);
                Assert.That(File.Exists(path), "the file is at the UTF-8 path");
                var back = Image.Load(path);
                Assert.AreEqual(w, back.Width);
                Assert.AreEqual(h, back.Height);
                Assert.AreEqual(PixelFormat.Rgb8, back.Format);
                Assert.AreEqual(TransferFunction.Srgb, back.Transfer);
                CollectionAssert.AreEqual(px, back.Bytes);
                var e = Assert.Throws<AerialIOException>(() => Image.Load(Path.Combine(dir, "nicht-da-ß.png")));
                StringAssert.Contains("nicht-da-ß.png", e.LibraryMessage);
            }
            finally { Directory.Delete(dir, true); }
        }

        [Test]
        public void ImageChecksItsSize()
        {
            Assert.Throws<ArgumentException>(() => new Image(new float[10], 2, 2, PixelFormat.Rgb32F));
            Assert.Throws<ArgumentException>(() => new Image(new byte[12], 2, 2, PixelFormat.Rgb32F));
            var img = new Image(4, 3, PixelFormat.Rgba32F);
            Assert.AreEqual(48, img.Floats.Length);
            Assert.AreEqual(64, img.StrideBytes);
            Assert.AreEqual(4, img.Channels);
            Assert.AreEqual(TransferFunction.Srgb, new Image(2, 2, PixelFormat.Rgb8).Transfer);
        }

        [Test]
        public void EstimateFromARenderedSkyFrame()
        {
            foreach (var t in new[] { 2.5, 4.0 })
            {
                var e = Sky.EstimateTurbidity(SkyImage(t), Sun);
                Assert.AreEqual(Termination.Converged, e.Termination);
                Assert.AreEqual(t, e.Turbidity, 0.01);
                Assert.AreEqual(3, e.Result.GetAirlight().Length);
                Assert.IsFalse(e.IsPoorFit, string.Join("; ", e.Warnings));
            }
            // a sky mask that hides every pixel leaves nothing to fit
            var sky = SkyImage(3.0);
            var mask = new Image(new byte[sky.Width * sky.Height], sky.Width, sky.Height, PixelFormat.R8, TransferFunction.Linear);
            var ex = Assert.Throws<AerialException>(() => Sky.EstimateTurbidity(sky, Sun, null, null, mask));
            Assert.AreEqual(Status.NoData, ex.Status);
            Assert.Throws<ArgumentException>(() => Sky.EstimateTurbidity(sky, Sun, null, null, new Image(3, 3, PixelFormat.R8)));
        }

        [Test]
        public void SkyMaskOfAModelSkyIsItsImageCircleAndAMastIsMasked()
        {
            const int size = 96;
            var sky = SkyImage(3.0, size);
            var withMast = SkyImage(3.0, size);
            for (int y = size / 2 + 12; y < size; ++y)  // a dark grey mast up from the bottom rim
                for (int x = size / 2 - 1; x <= size / 2 + 1; ++x)
                    for (int c = 0; c < 3; ++c) withMast.Floats[(y * size + x) * 3 + c] = 0.001f;
            var o = SkyMaskOptions.Defaults();
            o.MarginPx = 0;
            var m = Sky.SkyMask(new[] { sky }, o);
            Assert.AreEqual(PixelFormat.R8, m.Format);
            Assert.AreEqual(255, m.Bytes[(size / 2) * size + size / 2], "the zenith is sky");
            Assert.AreEqual(0, m.Bytes[0], "a corner, outside the image circle, is not");
            var masked = Sky.SkyMask(new[] { withMast }, o);
            Assert.AreEqual(0, masked.Bytes[(size - 10) * size + size / 2], "the mast is masked");
            Assert.AreEqual(255, masked.Bytes[(size - 10) * size + size / 2 + 10], "the sky beside it is not");
            // a series: the mast in one of two frames only stays sky with MinSkyFraction 0.5
            var series = Sky.SkyMask(new[] { sky, withMast }, o);
            Assert.AreEqual(255, series.Bytes[(size - 10) * size + size / 2]);
            Assert.Throws<ArgumentException>(() => Sky.SkyMask(new Image[0]));
            Assert.Throws<ArgumentException>(() => Sky.SkyMask(new[] { sky, SkyImage(3.0, 64) }));
            o.DarkRatio = 2;
            var e = Assert.Throws<AerialOutOfDomainException>(() => Sky.SkyMask(new[] { sky }, o));
            StringAssert.Contains("dark_ratio", e.LibraryMessage);
        }

        [Test]
        public void AirlightAndSunFromAFrame()
        {
            var sky = SkyImage(3.0);
            var a = Sky.EstimateAirlight(sky);
            Assert.AreEqual(3, a.Length);
            foreach (var c in a) Assert.That(c > 0 && c < 10, "airlight " + c);
            var ring = Sky.EstimateAirlightRing(sky, 8);
            Assert.AreEqual(24, ring.Length);
            double confidence;
            var sun = Sky.DetectSun(sky, out confidence);
            Assert.That(confidence >= 0 && confidence <= 1);
            Assert.That(sun.ZenithRad >= 0 && sun.ZenithRad <= Math.PI / 2);
        }

        [Test]
        public void ApplyRemoveTransferOnImages()
        {
            const int w = 8, h = 4;
            var src = new Image(w, h, PixelFormat.Rgb32F);
            var depth = new Image(w, h, PixelFormat.R32F);
            for (int i = 0; i < w * h; ++i)
            {
                depth.Floats[i] = i == 0 ? 0.0f : 150.0f * i * i;
                for (int c = 0; c < 3; ++c) src.Floats[3 * i + c] = 0.1f + 0.02f * i + 0.2f * c;
            }
            var atm = Atmosphere.Create(3.0);
            var o = RenderOptions.Defaults();
            o.Exact = 1;
            o.SetAirlight(0.8, 0.85, 0.9);
            CollectionAssert.AreEqual(new[] { 0.8, 0.85, 0.9 }, o.GetAirlight());
            using (var ctx = new Context("canon-eos-5d-mark-ii"))
            {
                var hazy = new Image(w, h, PixelFormat.Rgb32F);
                var report = Render.Apply(ctx, atm, src, depth, hazy, o);
                Assert.AreEqual((long)(w * h), report.PixelsProcessed + report.PixelsSkipped);
                var s = new double[w * h];
                for (int i = 0; i < s.Length; ++i) s[i] = depth.Floats[i];
                var g = ctx.Attenuation(atm, s);
                double[] air = { 0.8, 0.85, 0.9 };
                for (int i = 1; i < w * h; ++i)
                    for (int c = 0; c < 3; ++c)
                        if (depth.Floats[i] > report.SkipDistanceM)
                            Assert.AreEqual(src.Floats[3 * i + c] * g[3 * i + c] + air[c] * (1 - g[3 * i + c]),
                                            hazy.Floats[3 * i + c], 1e-5, "pixel " + i);
                // remove inverts apply while Γ is above the floor
                var clear = ctx.Remove(atm, hazy, depth, o);
                for (int i = 0; i < w * h; ++i)
                    for (int c = 0; c < 3; ++c)
                        if (g[3 * i + c] > 0.1) Assert.AreEqual(src.Floats[3 * i + c], clear.Floats[3 * i + c], 1e-4, "pixel " + i);
                // transfer to the same atmosphere and airlight changes nothing
                o.SetTargetAirlight(0.8, 0.85, 0.9);
                var same = ctx.Transfer(atm, atm, hazy, depth, o);
                for (int i = 0; i < same.Floats.Length; ++i) Assert.AreEqual(hazy.Floats[i], same.Floats[i], 1e-5);
                // in place, and a mask that protects every pixel
                var copy = new Image((float[])src.Floats.Clone(), w, h, PixelFormat.Rgb32F);
                Render.Apply(ctx, atm, copy, depth, copy, o);
                CollectionAssert.AreEqual(hazy.Floats, copy.Floats);
                var none = new Image(new byte[w * h], w, h, PixelFormat.R8, TransferFunction.Linear);
                var masked = new Image(w, h, PixelFormat.Rgb32F);
                var r2 = Render.Apply(ctx, atm, src, depth, masked, o, none);
                Assert.AreEqual(0L, r2.PixelsProcessed);
                CollectionAssert.AreEqual(src.Floats, masked.Floats);
                Assert.Throws<ArgumentException>(() => Render.Apply(ctx, atm, src, new Image(3, 3, PixelFormat.R32F), o));
                depth.Floats[5] = float.NaN;
                var e = Assert.Throws<AerialInvalidArgumentException>(() => ctx.Apply(atm, src, depth, o));
                StringAssert.Contains("depth", e.LibraryMessage);
            }
        }

        [Test]
        public void TrackerFromImages()
        {
            Tracker tracker;
            using (var ctx = new Context()) tracker = new Tracker(ctx);
            using (tracker)
            {
                var a = SkyImage(3.0);
                var r = tracker.Update(a, Sun, 0.0);
                Assert.That(r.IsEstimated && r.IsLutRebuilt);
                Assert.AreEqual(3.0, r.LutTurbidity, 0.01);
                Assert.IsFalse(tracker.Update(a, Sun, 0.1).IsEstimated, "an unchanged sky is skipped");
                var black = new Image(96, 96, PixelFormat.Rgb32F);
                var fresh = new Tracker(new Context());
                using (fresh)
                    Assert.AreEqual(Status.NoData, Assert.Throws<AerialException>(() => fresh.Update(black, Sun, 0.0)).Status);
            }
        }

        [Test]
        public void StringsAndNames()
        {
            Assert.AreEqual(1369623600.0, Sky.ParseUtc("2013-05-27T03:00:00Z"));
            Assert.Throws<AerialException>(() => Sky.ParseUtc("gestern"));
            Assert.AreEqual(LutLayout.DistanceTurbidity, Sky.LutLayoutFromName("distance-turbidity"));
            Assert.AreEqual("distance-turbidity", Sky.LutLayoutName(LutLayout.DistanceTurbidity));
            Assert.AreEqual(ProjectionKind.Equirectangular, Sky.ProjectionFromName("equirectangular"));
            Assert.AreEqual("kannala-brandt", Sky.ProjectionName(ProjectionKind.KannalaBrandt));
            Assert.AreEqual(ScatteringModel.Morales2014, Sky.ScatteringModelFromName(Sky.ScatteringModelName(ScatteringModel.Morales2014)));
            var e = Assert.Throws<AerialNotFoundException>(() => Sky.LutLayoutFromName("ünbekannt"));
            StringAssert.Contains("ünbekannt", e.LibraryMessage);
            var p = Sky.SunPosition("2013-05-27T03:00:00Z", 35.66, 139.68);
            Assert.That(p.ZenithRad > 0.2 && p.ZenithRad < 0.5);
        }

        [Test]
        public void ProjectionAccessorsAndPixels()
        {
            var p = Projection.Create(100, 100);
            var rot = p.GetRotation();
            CollectionAssert.AreEqual(new double[] { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, rot);
            p.SetCameraMatrix(new double[] { 50, 0, 50, 0, 50, 50, 0, 0, 1 });
            Assert.AreEqual(50.0, p.GetCameraMatrix()[2]);
            Assert.Throws<ArgumentException>(() => p.SetDistortion(new double[3]));
            Direction d;
            Assert.That(Sky.PixelToDirection(Projection.Create(100, 100), 50, 50, out d));
            Assert.AreEqual(0.0, d.ZenithRad, 0.02, "image centre looks up");
            double x, y;
            Assert.That(Sky.DirectionToPixel(Projection.Create(100, 100), new Direction(0, 0), out x, out y));
            Assert.AreEqual(50.0, x, 1e-9);
            var o = EstimateOptions.Defaults();
            o.SetLuminanceWeights(0.2, 0.7, 0.1);
            CollectionAssert.AreEqual(new[] { 0.2, 0.7, 0.1 }, o.GetLuminanceWeights());
        }

        [Test]
        public void LutExrIsWritten()
        {
            string path = Path.Combine(Path.GetTempPath(), "aerial-cs-lut-" + Guid.NewGuid().ToString("N") + ".exr");
            try
            {
                var d = LutDesc.Defaults();
                using (var ctx = new Context()) Sky.WriteLutExr(path, d, ctx.LutFill(d, Atmosphere.Create(3.0)));
                Assert.That(new FileInfo(path).Length > 100);
                Assert.Throws<ArgumentException>(() => Sky.WriteLutExr(path, d, new float[3]));
            }
            finally { if (File.Exists(path)) File.Delete(path); }
        }

        [Test]
        public void MissingLibraryMessageSaysWhatAndWhere()
        {
            var e = Loader.Missing("aerial", new DllNotFoundException("libaerial.so: cannot open shared object file"));
            Assert.IsInstanceOf<DllNotFoundException>(e);
            Assert.AreEqual("aerial", e.LibraryName);
            foreach (var want in new[] { "\"aerial\"", "Runtime/Plugins/", "cmake --build build --target aerial", "cannot open shared object" })
                StringAssert.Contains(want, e.Message);
            StringAssert.Contains("lacks a function", Loader.Missing("aerial", new EntryPointNotFoundException("x")).Message);
            Assert.DoesNotThrow(Loader.EnsureLoaded);
            Assert.That(Native.Library == "aerial" || Native.Library == "__Internal");
        }
    }
}
