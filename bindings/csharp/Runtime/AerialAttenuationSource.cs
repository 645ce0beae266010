// A component that keeps the attenuation LUT current and publishes it to every shader:
//   _AerialLut            the LUT texture (Γ_r, Γ_g, Γ_b, 1), Shader.SetGlobalTexture
//   _AerialLutParams      (layout, max distance m, row range min, row range max)
//   _AerialAirlight       I∞ (linear RGB), _AerialMetersPerUnit: scene units → metres
// T comes from a tracker (aerial_tracker) fed with sky frames: a readable sky texture (skyTexture,
// re-read every estimateIntervalS), or frames you pass to Feed(); or is set by hand (SetTurbidity).
// The LUT is refilled only when the tracker says so (TrackerUpdate.IsLutRebuilt), with the
// atmosphere the tracker returns (T, observerHeightM, model: nothing restated here), and the
// airlight follows the tracker's filtered one (airlightFromTracker).
using System;
using UnityEngine;

namespace Aerial.Unity
{
    [AddComponentMenu("Aerial/Aerial Attenuation Source")]
    [DisallowMultipleComponent]
    public sealed class AerialAttenuationSource : MonoBehaviour
    {
        public const string LutProperty = "_AerialLut";
        public const string LutParamsProperty = "_AerialLutParams";
        public const string AirlightProperty = "_AerialAirlight";
        public const string MetersPerUnitProperty = "_AerialMetersPerUnit";

        [Header("Camera and atmosphere")]
        [Tooltip("Built-in camera response (aerial_camera_count/get_info), e.g. srgb, canon-eos-5d-mark-ii")]
        public string cameraName = "srgb";
        [Tooltip("Turbidity used until the tracker has estimated one")]
        [Range(1f, 20f)] public float initialTurbidity = 2.5f;
        [Tooltip("Observer height h0 (m) of the atmosphere the tracker reports (read when enabled)")]
        public float observerHeightM = 0f;
        public Aerial.ScatteringModel scatteringModel = Aerial.ScatteringModel.Morales2014;
        [Tooltip("Horizon airlight I∞ in linear RGB (Eq. 16)")]
        public Color airlight = new Color(0.8f, 0.85f, 0.9f, 1f);
        [Tooltip("Take I∞ from the tracker: the sky frames' horizon band, filtered over frames (linear, the sky frame's scale)")]
        public bool airlightFromTracker = true;
        [Tooltip("Metres per scene unit: s in Eq. 16 is the view distance × this")]
        public float metersPerUnit = 1f;

        [Header("LUT (distance layout: T is baked in)")]
        public int lutWidth = 256;
        public float maxDistanceM = 100000f;

        [Header("Tracking")]
        [Tooltip("Optional readable sky frame (upward fisheye, north at the top); HDR textures are read as linear")]
        public Texture2D skyTexture;
        [Tooltip("Whether an 8-bit skyTexture holds sRGB-encoded values")]
        public bool skyTextureIsSrgb = true;
        [Tooltip("Seconds between reads of skyTexture")]
        public float estimateIntervalS = 1f;
        [Tooltip("Sun direction: zenith and azimuth in degrees (azimuth clockwise from north)")]
        public Vector2 sunZenithAzimuthDeg = new Vector2(45f, 180f);
        public Aerial.SkyModel skyModel = Aerial.SkyModel.Preetham;

        Aerial.Context context;
        Aerial.Tracker tracker;
        Texture2D lut;
        Aerial.LutDesc desc;
        double lutTurbidity;
        float nextEstimate;

        /// <summary>The T the LUT currently holds.</summary>
        public double LutTurbidity { get { return lutTurbidity; } }
        /// <summary>The last tracker result (null before the first estimated frame).</summary>
        public Aerial.TrackerUpdate LastResult { get; private set; }
        public Texture2D Lut { get { return lut; } }
        /// <summary>The last error of the tracker (e.g. no usable sky yet), null if none.</summary>
        public string LastError { get; private set; }

        public Aerial.Direction Sun
        {
            get
            {
                const float deg = Mathf.Deg2Rad;
                return new Aerial.Direction(sunZenithAzimuthDeg.x * deg, sunZenithAzimuthDeg.y * deg);
            }
            set
            {
                sunZenithAzimuthDeg = new Vector2((float)(value.ZenithRad * Mathf.Rad2Deg), (float)(value.AzimuthRad * Mathf.Rad2Deg));
            }
        }

        void OnEnable()
        {
            try
            {
                context = new Aerial.Context(cameraName);
                var options = Aerial.TrackerOptions.Defaults();
                options.ObserverHeightM = observerHeightM;  // the atmosphere the tracker reports
                options.ScatteringModel = (int)scatteringModel;
                tracker = new Aerial.Tracker(context, options);
                desc = Aerial.LutDesc.Defaults();
                desc.Layout = (int)Aerial.LutLayout.Distance;
                desc.Width = lutWidth;
                desc.MaxDistanceM = maxDistanceM;
                lutTurbidity = initialTurbidity;
                lut = AerialLutTexture.Create(context, desc, Atmosphere(lutTurbidity));
                Publish();
            }
            catch (Exception e)
            {
                Debug.LogException(e, this);  // AerialLibraryNotFoundException says where libaerial goes
                enabled = false;
            }
        }

        void OnDisable()
        {
            if (tracker != null) tracker.Dispose();
            if (context != null) context.Dispose();
            tracker = null;
            context = null;
            if (lut != null)
            {
                if (Application.isPlaying) Destroy(lut);
                else DestroyImmediate(lut);
            }
            lut = null;
        }

        void Update()
        {
            if (tracker == null) return;
            if (skyTexture != null && Time.time >= nextEstimate)
            {
                nextEstimate = Time.time + estimateIntervalS;
                Feed(AerialLutTexture.ToImage(skyTexture, skyTextureIsSrgb ? Aerial.TransferFunction.Srgb : Aerial.TransferFunction.Linear),
                     Sun, Time.timeAsDouble);
            }
            Publish();
        }

        Aerial.Atmosphere Atmosphere(double turbidity)
        {
            return Aerial.Atmosphere.Create(turbidity, observerHeightM, scatteringModel);
        }

        /// <summary>Feed one sky frame taken at timeS (seconds, non-decreasing). Refills the LUT
        /// with the tracker's atmosphere when the tracked T moved enough, and takes its filtered
        /// airlight (airlightFromTracker); returns false (LastError set) when the frame could not
        /// be used, e.g. no usable sky yet.</summary>
        public bool Feed(Aerial.Image frame, Aerial.Direction sun, double timeS, Aerial.Projection? projection = null)
        {
            if (tracker == null) return false;
            var o = Aerial.EstimateOptions.Defaults();
            o.Model = skyModel;
            try
            {
                var r = tracker.Update(frame, sun, timeS, o, projection);
                LastResult = r;
                LastError = null;
                if (r.IsLutRebuilt) SetAtmosphere(r.Atmosphere);
                if (airlightFromTracker && r.IsAirlightValid)
                {
                    double[] a = r.GetAirlight();
                    airlight = new Color((float)a[0], (float)a[1], (float)a[2], 1f);
                }
                return true;
            }
            catch (Aerial.AerialException e)
            {
                LastError = e.Message;
                return false;
            }
        }

        /// <summary>Refill the LUT for a turbidity (e.g. an estimate's AttenuationTurbidity), at
        /// observerHeightM and scatteringModel.</summary>
        public void SetTurbidity(double turbidity)
        {
            SetAtmosphere(Atmosphere(turbidity));
        }

        /// <summary>Refill the LUT for an atmosphere as is (e.g. TrackerUpdate.Atmosphere).</summary>
        public void SetAtmosphere(Aerial.Atmosphere atmosphere)
        {
            if (context == null || lut == null) return;
            AerialLutTexture.Update(lut, context, desc, atmosphere);
            lutTurbidity = atmosphere.Turbidity;
            Publish();
        }

        /// <summary>Set the global shader properties (called every frame).</summary>
        public void Publish()
        {
            if (lut == null) return;
            Shader.SetGlobalTexture(LutProperty, lut);
            Shader.SetGlobalVector(LutParamsProperty, new Vector4(desc.Layout, (float)desc.MaxDistanceM, 0f, 0f));
            Shader.SetGlobalVector(AirlightProperty, new Vector4(airlight.r, airlight.g, airlight.b, 1f));
            Shader.SetGlobalFloat(MetersPerUnitProperty, metersPerUnit);
        }
    }
}
