// The camera fields of the ABI through the C# binding, checked by what the library does with them:
// the response exponent (EstimateOptions.Response / ResponseExponent, the result's p, its σ and
// corr(T, p)), the parts of σ_T, the new poor-fit flags and their warnings, and the projection's
// centre offset, image-circle radius and mirror. A field mirrored at the wrong place (or two
// fields of one type swapped, which the layout test would pass) changes these values.
using System;
using System.Globalization;
using System.Runtime.InteropServices;
using NUnit.Framework;

namespace Aerial.Tests
{
    [TestFixture]
    public class CameraFieldsTests
    {
        const double Deg = Math.PI / 180;
        const int Size = 256;
        const double TTrue = 3.0;
        static readonly Direction Sun = new Direction(40 * Deg, 135 * Deg);
        // A fitted exponent on these 8-bit frames is biased by the 8-bit steps and the clip at 255:
        // up to 1.7 % of the p the frame was encoded with (p = 0.45); 3 % bounds that with a margin.
        const double PRelTol = 0.03;
        // T fitted with the right response on the rendered Preetham sky of T = 3 is off by up to
        // 1.5 % for the same reason; 2 % bounds it.
        const double TRelTol = 0.02;
        // A wrong response exponent held (p = 1 on a p = 0.45 frame) moves T by far more than that.
        const double TWrongResponseMinError = 1.0;
        // pixel → direction → pixel in double arithmetic
        const double RoundTripPx = 1e-9;

        static double SrgbEncode(double v)
        {
            v = Math.Max(0.0, Math.Min(1.0, v));
            return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.Pow(v, 1 / 2.4) - 0.055;
        }

        /// <summary>An 8-bit sRGB frame whose decoded values are (luminance / max)^p.</summary>
        static byte[] ToneCurved(double p)
        {
            var lin = TestSkies.Render(Size, Sun, TTrue);
            float max = 0;
            foreach (var v in lin) max = Math.Max(max, v);
            var px = new byte[lin.Length];
            for (int i = 0; i < lin.Length; ++i)
                px[i] = (byte)Math.Round(SrgbEncode(Math.Pow(lin[i] / max, p)) * 255);
            return px;
        }

        /// <summary>The library's own 8-bit sRGB render of the sky.</summary>
        static byte[] Rendered8Bit()
        {
            var px = new byte[Size * Size * 3];
            var pin = GCHandle.Alloc(px, GCHandleType.Pinned);
            try
            {
                var v = View8(pin);
                var d = SkyRenderDesc.Defaults();
                d.Turbidity = TTrue;
                d.Sun = Sun;
                double lmax;
                Api.Check(Native.aerial_sky_render(ref d, ref v, out lmax), "aerial_sky_render");
            }
            finally { pin.Free(); }
            return px;
        }

        static ImageView View8(GCHandle pin)
        {
            return new ImageView { Data = pin.AddrOfPinnedObject(), Width = Size, Height = Size, StrideBytes = Size * 3,
                                   Format = (int)PixelFormat.Rgb8, Transfer = (int)TransferFunction.Srgb };
        }

        static Estimate Estimate8(byte[] px, EstimateOptions o)
        {
            var pin = GCHandle.Alloc(px, GCHandleType.Pinned);
            try
            {
                o.SampleCount = 1000;
                return Api.EstimateTurbidity(View8(pin), Projection.Create(Size, Size), Sun, o);
            }
            finally { pin.Free(); }
        }

        static EstimateOptions Options(ResponseMode mode, double exponent = 1.0)
        {
            var o = EstimateOptions.Defaults();
            o.Response = mode;
            o.ResponseExponent = exponent;
            return o;
        }

        [Test]
        public void ResponseDefaults()
        {
            var o = EstimateOptions.Defaults();
            Assert.AreEqual(ResponseMode.Auto, o.Response);
            Assert.AreEqual(1.0, o.ResponseExponent);
            Assert.AreEqual(20 * Deg, o.PoorFitSunMovedRad, 1e-12);  // the field before the appended ones
            var r = EstimateResult.Defaults();
            Assert.AreEqual(0u, r.Flags & (uint)EstimateFlags.ResponseFitted);
            var p = Projection.Defaults();
            CollectionAssert.AreEqual(new double[2], p.GetCenterOffsetPx());
            CollectionAssert.AreEqual(new double[6], p.GetRadialPolynomial());
            Assert.AreEqual(0.0, p.RadiusPx);
            Assert.IsFalse(p.IsMirrored);
            var bad = Options((ResponseMode)7);
            var e = Assert.Throws<AerialInvalidArgumentException>(() => Estimate8(Rendered8Bit(), bad));
            StringAssert.Contains("response_mode", e.LibraryMessage);
        }

        [Test]
        public void LibraryRendered8BitSkyFitsALinearResponse()
        {
            var r = Estimate8(Rendered8Bit(), Options(ResponseMode.FitExponent));
            Assert.That(r.IsResponseFitted && (r.Flags & EstimateFlags.ResponseFitted) != 0, r.Flags.ToString());
            Assert.AreEqual(1.0, r.ResponseExponent, PRelTol);
            Assert.That(r.ResponseExponentSigma > 0 && r.ResponseExponentSigma < 0.01, r.ResponseExponentSigma.ToString());
            Assert.That(Math.Abs(r.TurbidityResponseCorrelation) > 0
                        && Math.Abs(r.TurbidityResponseCorrelation) <= Native.ResponseSeparableCorrelation);
            Assert.AreEqual(TTrue, r.Turbidity, TTrue * TRelTol);
            // within its noise: no jackknife, σ_T is the curvature's; no better sun
            Assert.That(double.IsNaN(r.TurbiditySigmaSky));
            Assert.AreEqual(r.TurbiditySigmaFit, r.TurbiditySigma);
            Assert.AreEqual(1.0, r.SunMismatchCostRatio);
            Assert.That(Estimate8(Rendered8Bit(), EstimateOptions.Defaults()).IsResponseFitted, "auto fits an 8-bit frame");
        }

        [Test]
        public void ToneCurveExponentIsFittedAndAHeldOneReachesTheFit()
        {
            const double p = 0.45;
            var frame = ToneCurved(p);
            var fit = Estimate8(frame, Options(ResponseMode.FitExponent));
            Assert.That(fit.IsResponseFitted && !fit.IsPoorFit, string.Join("; ", fit.Warnings));
            Assert.AreEqual(p, fit.ResponseExponent, p * PRelTol);
            Assert.AreEqual(TTrue, fit.Turbidity, TTrue * TRelTol);
            var held = Estimate8(frame, Options(ResponseMode.Held, p));
            Assert.IsFalse(held.IsResponseFitted);
            Assert.AreEqual(p, held.ResponseExponent);
            Assert.AreEqual(0.0, held.ResponseExponentSigma);
            Assert.AreEqual(0.0, held.TurbidityResponseCorrelation);
            Assert.AreEqual(TTrue, held.Turbidity, TTrue * TRelTol);
            var wrong = Estimate8(frame, Options(ResponseMode.Held));  // p = 1: the tone curve read as linear
            Assert.AreEqual(1.0, wrong.ResponseExponent);
            Assert.That(Math.Abs(wrong.Turbidity - TTrue) > TWrongResponseMinError, wrong.Turbidity.ToString());
            // model error: the sector jackknife runs and σ_T is the larger part
            Assert.That(!double.IsNaN(wrong.TurbiditySigmaSky) && wrong.TurbiditySigmaSky != wrong.TurbiditySigmaFit);
            Assert.AreEqual(Math.Max(wrong.TurbiditySigmaFit, wrong.TurbiditySigmaSky), wrong.TurbiditySigma);
        }

        [Test]
        public void NewPoorFitFlagsHaveWarnings()
        {
            var inv = CultureInfo.InvariantCulture;
            // near a bound: held p = 1 on a p = 0.6 frame, the range cut just above its T
            var o = Options(ResponseMode.Held);
            o.TurbidityMax = 3.2;
            var r = Estimate8(ToneCurved(0.6), o);
            Assert.That((r.Flags & EstimateFlags.NearBound) != 0 && r.IsPoorFit, r.Flags.ToString());
            Assert.That(3.2 - r.Turbidity < r.TurbiditySigma);
            Assert.That(Array.Exists(ListOf(r), w => w.Contains("within one sigma") && w.Contains("[1.7, 3.2]")
                                                     && w.Contains(r.TurbiditySigma.ToString("F3", inv))),
                        string.Join("; ", r.Warnings));
            // the sun given 180° off on a Hosek–Wilkie sky
            var hw = TestSkies.Render(Size, Sun, 4.0, SkyModel.HosekWilkie);
            var pin = GCHandle.Alloc(hw, GCHandleType.Pinned);
            try
            {
                var v = new ImageView { Data = pin.AddrOfPinnedObject(), Width = Size, Height = Size, StrideBytes = Size * 12,
                                        Format = (int)PixelFormat.Rgb32F, Transfer = (int)TransferFunction.Linear };
                var so = EstimateOptions.Defaults();
                so.SampleCount = 1000;
                r = Api.EstimateTurbidity(v, Projection.Create(Size, Size), new Direction(Sun.ZenithRad, Sun.AzimuthRad + Math.PI), so);
            }
            finally { pin.Free(); }
            Assert.That((r.Flags & EstimateFlags.SunMismatch) != 0 && r.IsPoorFit, r.Flags.ToString());
            Assert.That(r.SunMismatchCostRatio < Native.SunMismatchCostRatio);
            Assert.That(Array.Exists(ListOf(r), w => w.Contains("another sun")
                                                     && w.Contains((100 * r.SunMismatchCostRatio).ToString("F0", inv) + " %")),
                        string.Join("; ", r.Warnings));
        }

        static string[] ListOf(Estimate r)
        {
            var a = new string[r.Warnings.Count];
            r.Warnings.CopyTo(a, 0);
            return a;
        }

        [Test]
        public void MirroredReflectsEastAndWestAndRoundTrips()
        {
            var plain = Projection.Create(200, 100);
            var mirror = plain;
            mirror.IsMirrored = true;
            Assert.AreEqual(1, mirror.Mirrored);
            foreach (var xy in new[] { new[] { 130.5, 40.5 }, new[] { 80.25, 70.0 } })
            {
                Direction a, b;
                Assert.That(Sky.PixelToDirection(plain, xy[0], xy[1], out a));
                Assert.That(Sky.PixelToDirection(mirror, xy[0], xy[1], out b));
                Assert.AreEqual(a.ZenithRad, b.ZenithRad, 1e-12);
                // north 0: the map of the sky has each azimuth φ where the view from below has −φ
                Assert.AreEqual(0.0, Math.IEEERemainder(a.AzimuthRad + b.AzimuthRad, 2 * Math.PI), 1e-12);
                Assert.That(Math.Abs(a.AzimuthRad - b.AzimuthRad) > 1e-3);
                double x, y;
                Assert.That(Sky.DirectionToPixel(plain, a, out x, out y));
                Assert.AreEqual(xy[0], x, RoundTripPx);
                Assert.AreEqual(xy[1], y, RoundTripPx);
                Assert.That(Sky.DirectionToPixel(mirror, b, out x, out y));
                Assert.AreEqual(xy[0], x, RoundTripPx);
                Assert.AreEqual(xy[1], y, RoundTripPx);
            }
            var east = new Direction(45 * Deg, 90 * Deg);
            double xp, yp, xm, ym;
            Sky.DirectionToPixel(plain, east, out xp, out yp);
            Sky.DirectionToPixel(mirror, east, out xm, out ym);
            Assert.That(xp < 100 && xm > 100);
            Assert.AreEqual(200 - xp, xm, RoundTripPx);
            Assert.AreEqual(yp, ym, RoundTripPx);
        }

        [Test]
        public void CenterOffsetAndRadiusMoveTheImageCircle()
        {
            var p = Projection.Create(200, 100);
            p.SetCenterOffsetPx(10, -5);
            double x, y;
            Assert.That(Sky.DirectionToPixel(p, new Direction(0, 0), out x, out y));
            Assert.AreEqual(110.0, x, RoundTripPx);
            Assert.AreEqual(45.0, y, RoundTripPx);
            p = Projection.Create(200, 100);
            p.RadiusPx = 40;  // equidistant, fov 180°: the horizon on the circle; east on the left
            Assert.That(Sky.DirectionToPixel(p, new Direction(Math.PI / 2, Math.PI / 2), out x, out y));
            Assert.AreEqual(60.0, x, RoundTripPx);
            Assert.AreEqual(50.0, y, RoundTripPx);
            // fisheye polynomial with the header's Sigma 8 mm coefficients
            var c = new[] { 0.7230, 0.0252, -0.0499, -0.0004325, 0, 0 };
            p = Projection.Create(200, 100, ProjectionKind.FisheyePolynomial);
            p.RadiusPx = 50;
            p.SetRadialPolynomial(c);
            CollectionAssert.AreEqual(c, p.GetRadialPolynomial());
            double theta = 60 * Deg, r = 0;
            for (int k = 0; k < 6; ++k) r += c[k] * Math.Pow(theta, k + 1);
            Assert.That(Sky.DirectionToPixel(p, new Direction(theta, Math.PI / 2), out x, out y));
            Assert.AreEqual(100 - 50 * r, x, 1e-9);
            Assert.AreEqual(50.0, y, 1e-9);
            Assert.AreEqual("fisheye-polynomial", Sky.ProjectionName(ProjectionKind.FisheyePolynomial));
            Assert.AreEqual(ProjectionKind.Pinhole, Sky.ProjectionFromName("pinhole"));
        }
    }
}
