// The frame loop through the C# binding: Tracker.Update returns the
// atmosphere and a filtered airlight that go straight into Context.LutFill and Render.Apply. The C
// ABI test tests/capi/tracker_frame_flow_test.cpp checks the flow in full; this checks that the
// binding carries it unchanged.
using System;
using System.Runtime.InteropServices;
using NUnit.Framework;

namespace Aerial.Tests
{
    [TestFixture]
    public class FrameFlowTests
    {
        const int Size = 96;
        const double Deg = Math.PI / 180.0;
        const double DtS = 0.1, TauS = 0.5;
        static readonly Direction Sun = new Direction(40 * Deg, 135 * Deg);

        static float[] Sky(double turbidity) { return TestSkies.Render(Size, Sun, turbidity); }

        [Test]
        public void TrackerResultGoesStraightIntoLutFillAndApply()
        {
            float[] a = Sky(3.0), b = Sky(6.0);
            var o = TrackerOptions.Defaults();
            o.ObserverHeightM = 250.0;  // not the defaults: the result takes them from the options
            o.ScatteringModel = (int)ScatteringModel.Zhao;
            o.AirlightTimeConstantS = TauS;
            using (var ctx = new Context())
            using (var tracker = new Tracker(ctx, o))
            {
                var results = new TrackerUpdate[25];  // 0.5 s of T = 3, then 2 s (4τ) of T = 6
                for (int k = 0; k < results.Length; ++k)
                {
                    var r = results[k] = tracker.Update(k < 5 ? a : b, Size, Size, Sun, k * DtS);
                    Assert.AreEqual(Marshal.SizeOf(typeof(Atmosphere)), (int)r.Atmosphere.StructSize);
                    Assert.AreEqual(r.Turbidity, r.Atmosphere.Turbidity, "frame " + k);
                    Assert.AreEqual(r.AttenuationTurbidity, r.Atmosphere.Turbidity, "frame " + k);
                    Assert.AreEqual(250.0, r.Atmosphere.ObserverHeightM);
                    Assert.AreEqual((int)ScatteringModel.Zhao, r.Atmosphere.ScatteringModel);
                    Assert.AreEqual(SkyModel.Preetham, r.Model);
                    Assert.That(r.IsAirlightValid, "frame " + k);
                }
                double[] mA = results[0].Estimate.GetAirlight(), mB = results[5].Estimate.GetAirlight();
                for (int c = 0; c < 3; ++c) Assert.That(Math.Abs(mA[c] - mB[c]) > 1e-3, "premise: the step moves channel " + c);
                for (int k = 0; k < results.Length; ++k)
                {
                    var al = results[k].GetAirlight();
                    for (int c = 0; c < 3; ++c)
                    {
                        if (k < 5) { Assert.AreEqual(mA[c], al[c], "frame " + k); continue; }
                        // the exponential filter's step response (every B frame measures mB)
                        double envelope = Math.Abs(mA[c] - mB[c]) * Math.Exp(-(k * DtS - 4 * DtS) / TauS);
                        Assert.That(Math.Abs(al[c] - mB[c]) <= envelope * (1 + 1e-9) + 1e-15, "frame " + k + " channel " + c);
                    }
                }
                var last = results[results.Length - 1];
                // no usable sky (dark): the airlight and the atmosphere are held
                var held = tracker.Update(new float[Size * Size * 3], Size, Size, Sun, 2.5);
                Assert.That(!held.IsEstimated && held.IsAirlightValid);
                CollectionAssert.AreEqual(last.GetAirlight(), held.GetAirlight());
                Assert.AreEqual(last.Atmosphere.Turbidity, held.Atmosphere.Turbidity);

                // The atmosphere as returned fills the same LUT and renders the same pixels as
                // the one restated by hand.
                TrackerUpdate rebuilt = last;
                foreach (var r in results) if (r.IsLutRebuilt) rebuilt = r;
                var desc = LutDesc.Defaults();
                var byHand = Atmosphere.Create(rebuilt.LutTurbidity, 250.0, ScatteringModel.Zhao);
                CollectionAssert.AreEqual(ctx.LutFill(desc, byHand), ctx.LutFill(desc, rebuilt.Atmosphere));
                CollectionAssert.AreNotEqual(ctx.LutFill(desc, Atmosphere.Create(rebuilt.LutTurbidity)),
                                             ctx.LutFill(desc, rebuilt.Atmosphere));
                const int w = 64, h = 48;
                var scene = new float[w * h * 3];
                var depth = new float[w * h];
                for (int i = 0; i < w * h; ++i)
                {
                    depth[i] = 100f + 400f * i;  // to 1228 km: the far pixels are all airlight
                    for (int c = 0; c < 3; ++c) scene[3 * i + c] = 0.1f + 0.2f * c + 0.0001f * (i % 97);
                }
                var src = new Image(scene, w, h);
                var dep = new Image(depth, w, h, PixelFormat.R32F);
                var ro = RenderOptions.Defaults();
                var airlight = last.GetAirlight();
                ro.SetAirlight(airlight[0], airlight[1], airlight[2]);
                var hazy = Render.Apply(ctx, last.Atmosphere, src, dep, ro);
                byHand.Turbidity = last.Turbidity;
                CollectionAssert.AreEqual(Render.Apply(ctx, byHand, src, dep, ro).Floats, hazy.Floats);
                for (int c = 0; c < 3; ++c)
                    Assert.AreEqual(airlight[c], hazy.Floats[3 * (w * h - 1) + c], 1e-3 * airlight[c]);
            }
        }

        [Test]
        public void AirlightOptionDefaults()
        {
            var o = TrackerOptions.Defaults();
            var a = Atmosphere.Defaults();
            Assert.That(o.AirlightTimeConstantS > 0 && o.AirlightOutlierRatio > 1);
            Assert.AreEqual(a.ObserverHeightM, o.ObserverHeightM);
            Assert.AreEqual(a.ScatteringModel, o.ScatteringModel);
            var r = TrackerResult.Defaults();
            Assert.That(!r.IsAirlightValid && r.GetAirlight() == null);
        }
    }
}
