// Aerial.cs — C# P/Invoke binding of libaerial (capi/include/aerial/aerial.h), for .NET, Mono and
// Unity. Every function of the header is declared in Aerial.Native; the rest of this file is a
// thin, safe layer over it (exceptions carrying aerial_last_error(), a SafeHandle for contexts,
// trackers and videos, struct_size filled through the aerial_*_defaults() calls).
//
// ABI rules followed here (DESIGN.md): structs are blittable and laid out sequentially like the C
// structs (fixed-size arrays as `fixed` buffers, hence `unsafe`), booleans are int (C int32_t),
// strings cross as NUL-terminated UTF-8 byte arrays, opaque handles as IntPtr / SafeHandle.
// A symbol that the loaded library does not export throws EntryPointNotFoundException when first
// called, not when the assembly loads.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using System.Text;

namespace Aerial
{
    public enum Status
    {
        Ok = 0,
        InvalidArgument = 1,
        OutOfDomain = 2,
        BufferTooSmall = 3,
        Io = 4,
        Parse = 5,
        NotFound = 6,
        NoData = 7,
        NotConverged = 8,
        Unsupported = 9,
        OutOfMemory = 10,
        Internal = 11,
    }

    public enum ScatteringModel { Morales2014 = 0, Zhao = 1, Preetham1999 = 2 }
    public enum WeatherClass { ExceptionallyClear = 0, VeryClear = 1, Clear = 2, LightHaze = 3, Haze = 4, Fog = 5 }
    public enum LutLayout { Distance = 0, DistanceTurbidity = 1, DistanceElevation = 2 }
    public enum TexelFormat { Rgba32F = 0, Rgba16F = 1 }
    public enum PixelFormat { Rgb8 = 0, Rgba8 = 1, Bgr8 = 2, Rgb32F = 3, Rgba32F = 4, R32F = 5, R8 = 6 }
    public enum TransferFunction { Linear = 0, Srgb = 1 }
    public enum ProjectionKind { FisheyeEquidistant = 0, FisheyeEquisolid = 1, Equirectangular = 2, KannalaBrandt = 3 }
    public enum RobustMode { Auto = 0, Off = 1, Ransac = 2 }
    public enum Termination { Converged = 0, NoConvergence = 1, Failure = 2 }
    /// <summary>aerial_sky_model: the sky model an estimate fits or a sky render draws.</summary>
    public enum SkyModel { Preetham = 0, HosekWilkie = 1 }

    /// <summary>aerial_estimate_options.refine_sun (AERIAL_REFINE_SUN_*).</summary>
    public enum RefineSunMode { Off = 0, Full = 1, Azimuth = 2 }

    [Flags]
    public enum EstimateFlags : uint
    {
        None = 0, RansacSkipped = 0x1, RansacUsed = 0x2, SunRefined = 0x4, AtBound = 0x8, AirlightSet = 0x10,
        PoorFit = 0x20,       // do not trust T: one of the three below, or AtBound
        HighResidual = 0x40,  // ResidualRms > options.PoorFitResidualRms
        FewInliers = 0x80,    // inliers < PoorFitInlierFraction of the fitted samples
        SunMoved = 0x100,     // the refined sun is > PoorFitSunMovedRad from the given one
    }

    // ------------------------------------------------------------------------------------------
    // Blittable mirrors of the header's structs (same field order and types)
    // ------------------------------------------------------------------------------------------
    [StructLayout(LayoutKind.Sequential)]
    public struct Atmosphere
    {
        public uint StructSize;
        public double Turbidity;          // T >= 1
        public double ObserverHeightM;    // h0, [-500, 20000] m
        public int Model;                 // ScatteringModel

        public static Atmosphere Defaults()
        {
            var a = new Atmosphere { StructSize = (uint)Marshal.SizeOf(typeof(Atmosphere)) };
            Api.Check(Native.aerial_atmosphere_defaults(ref a), "aerial_atmosphere_defaults");
            return a;
        }

        public static Atmosphere Create(double turbidity, double observerHeightM = 0.0,
                                        ScatteringModel model = ScatteringModel.Morales2014)
        {
            var a = Defaults();
            a.Turbidity = turbidity;
            a.ObserverHeightM = observerHeightM;
            a.Model = (int)model;
            return a;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Direction
    {
        public double ZenithRad;
        public double AzimuthRad;
        public Direction(double zenithRad, double azimuthRad) { ZenithRad = zenithRad; AzimuthRad = azimuthRad; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ContextOptions
    {
        public uint StructSize;
        public double WavelengthStepNm;
        public int ThreadCount;

        public static ContextOptions Defaults()
        {
            var o = new ContextOptions { StructSize = (uint)Marshal.SizeOf(typeof(ContextOptions)) };
            Api.Check(Native.aerial_context_options_defaults(ref o), "aerial_context_options_defaults");
            return o;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct CameraInfoNative
    {
        public uint StructSize;
        public fixed byte Name[64];
        public fixed byte Source[192];
        public double WavelengthMinNm;
        public double WavelengthMaxNm;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct LutDesc
    {
        public uint StructSize;
        public int Layout;               // LutLayout
        public int Width;
        public int Height;
        public int TexelFormat;          // TexelFormat
        public double MaxDistanceM;
        public double TurbidityMin;
        public double TurbidityMax;
        public double ElevationMinRad;
        public double ElevationMaxRad;

        public static LutDesc Defaults()
        {
            var d = new LutDesc { StructSize = (uint)Marshal.SizeOf(typeof(LutDesc)) };
            Api.Check(Native.aerial_lut_desc_defaults(ref d), "aerial_lut_desc_defaults");
            return d;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ImageView
    {
        public IntPtr Data;
        public int Width;
        public int Height;
        public long StrideBytes;
        public int Format;               // PixelFormat
        public int Transfer;             // TransferFunction
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct Projection
    {
        public uint StructSize;
        public int Kind;                 // ProjectionKind
        public int Width;
        public int Height;
        public double FovRad;
        public double NorthRad;
        public fixed double CameraMatrix[9];
        public fixed double Distortion[4];
        public fixed double Rotation[9];

        public static Projection Defaults()
        {
            var p = new Projection { StructSize = (uint)Marshal.SizeOf(typeof(Projection)) };
            Api.Check(Native.aerial_projection_defaults(ref p), "aerial_projection_defaults");
            return p;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SunQuery
    {
        public uint StructSize;
        public double UnixTimeS;
        public double LatitudeDeg;
        public double LongitudeDeg;
        public double ElevationM;
        public double PressureMbar;
        public double TemperatureC;
        public double DeltaTS;

        public static SunQuery Defaults()
        {
            var q = new SunQuery { StructSize = (uint)Marshal.SizeOf(typeof(SunQuery)) };
            Api.Check(Native.aerial_sun_query_defaults(ref q), "aerial_sun_query_defaults");
            return q;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SunPosition
    {
        public uint StructSize;
        public double ZenithRad;
        public double AzimuthRad;
        public double ApparentZenithRad;
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct EstimateOptions
    {
        public uint StructSize;
        public int SampleCount;
        public ulong Seed;
        public int RobustMode;           // RobustMode
        public int RansacIterations;
        public double RansacThreshold;
        public int RefineSun;            // RefineSunMode (set it through RefineSunMode): 0 off, 1 full, 2 azimuth only
        public double MinElevationRad;
        public double SunExclusionRad;
        public double SaturationLevel;
        public double DarkLevel;
        public double TurbidityMin;      // 0 (default): the sky model's bound (Preetham 1.7, Hosek–Wilkie 1)
        public double TurbidityMax;      // 0 (default): the sky model's bound (Preetham 25, Hosek–Wilkie 10)
        public fixed double LuminanceWeights[3];
        public IntPtr SkyMask;           // const aerial_image_view* (optional)
        // appended in 0.2.0
        public int SkyModel;             // SkyModel. Default Preetham
        public double GroundAlbedo;      // Hosek–Wilkie's ground albedo, [0, 1]. Default 0.2
        public double SunSearchRad;      // RefineSun: coarse sun search radius. Default 25°
        public double CircumsolarRad;    // samples this close to the sun are not fitted. Default 10°
        public double PoorFitResidualRms;    // PoorFit above this RMS log residual. Default 0.2
        public double PoorFitInlierFraction; // PoorFit below this inlier fraction. Default 0.5
        public double PoorFitSunMovedRad;    // PoorFit when the refined sun moved more. Default 20°

        /// <summary>SkyModel as the enum.</summary>
        public Aerial.SkyModel Model
        {
            get { return (Aerial.SkyModel)SkyModel; }
            set { SkyModel = (int)value; }
        }

        /// <summary>RefineSun as the enum (AERIAL_REFINE_SUN_*): Off; Full refines the sun's zenith
        /// and azimuth with T (a sun detected in the frame, or guessed); Azimuth refines only the
        /// azimuth and keeps the given zenith exactly (a sun from time and place has the right
        /// elevation, a camera's heading error moves only the azimuth). Other values are refused
        /// by the library (AerialInvalidArgumentException naming refine_sun).</summary>
        public Aerial.RefineSunMode RefineSunMode
        {
            get { return (Aerial.RefineSunMode)RefineSun; }
            set { RefineSun = (int)value; }
        }

        /// <summary>The turbidity bounds a fit uses: TurbidityMin/Max with 0 replaced by the sky
        /// model's domain.</summary>
        public void EffectiveTurbidityBounds(out double min, out double max)
        {
            bool hw = SkyModel == (int)Aerial.SkyModel.HosekWilkie;
            min = TurbidityMin != 0 ? TurbidityMin : hw ? Native.HosekTurbidityMin : Native.SkyTurbidityMin;
            max = TurbidityMax != 0 ? TurbidityMax : hw ? Native.HosekTurbidityMax : Native.SkyTurbidityMax;
        }

        public static EstimateOptions Defaults()
        {
            var o = new EstimateOptions { StructSize = (uint)Marshal.SizeOf(typeof(EstimateOptions)) };
            Api.Check(Native.aerial_estimate_options_defaults(ref o), "aerial_estimate_options_defaults");
            return o;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct EstimateResult
    {
        public uint StructSize;
        public double Turbidity;
        public double TurbiditySigma;
        public int Termination;          // Termination
        public int Iterations;
        public double InitialCost;
        public double FinalCost;
        public int SamplesUsed;
        public int Inliers;
        public int RobustUsed;           // bool
        public uint Flags;               // EstimateFlags
        public Direction Sun;
        public fixed double AirlightRgb[3];
        // appended in 0.2.0
        public int SkyModel;             // SkyModel fitted
        public int CircumsolarExcluded;  // samples left out within CircumsolarRad of the sun
        public double GroundAlbedo;      // the albedo assumed (Hosek–Wilkie)
        public double AttenuationTurbidity;      // the T that drives Γ, LUTs and apply (= Turbidity for Preetham)
        public double AttenuationTurbiditySigma; // its 1σ
        public double ResidualRms;       // RMS log-luminance residual over the inliers
        public double ModelSigma;        // model-error scale beyond the input's noise

        public Aerial.SkyModel Model { get { return (Aerial.SkyModel)SkyModel; } }
        public EstimateFlags FlagSet { get { return (EstimateFlags)Flags; } }
        public bool IsPoorFit { get { return (Flags & (uint)EstimateFlags.PoorFit) != 0; } }

        /// <summary>One human-readable reason per poor-fit flag (high residual, few inliers, T at a
        /// bound, sun moved), with the values and the thresholds of `options` (the options of the
        /// fit); givenSun: the sun passed in, for how far the refined one moved (null: not said).</summary>
        public List<string> GetWarnings(EstimateOptions options, Direction? givenSun)
        {
            var inv = System.Globalization.CultureInfo.InvariantCulture;
            var w = new List<string>();
            string model = Api.SkyModelName((Aerial.SkyModel)SkyModel) ?? SkyModel.ToString(inv);
            if ((Flags & (uint)EstimateFlags.HighResidual) != 0)
                w.Add(string.Format(inv, "high residual: RMS log-luminance residual {0:F3} > PoorFitResidualRms {1:F3}",
                                    ResidualRms, options.PoorFitResidualRms));
            if ((Flags & (uint)EstimateFlags.FewInliers) != 0)
            {
                int fitted = SamplesUsed - CircumsolarExcluded;
                w.Add(string.Format(inv, "few inliers: {0} of {1} fitted samples ({2:F0} %) < PoorFitInlierFraction {3:F0} %",
                                    Inliers, fitted, fitted > 0 ? 100.0 * Inliers / fitted : 0.0,
                                    100.0 * options.PoorFitInlierFraction));
            }
            if ((Flags & (uint)EstimateFlags.AtBound) != 0)
            {
                var o = options;
                o.SkyModel = SkyModel;
                double lo, hi;
                o.EffectiveTurbidityBounds(out lo, out hi);
                w.Add(string.Format(inv, "turbidity at a bound: T = {0:F3} on the {1} bound of [{2}, {3}] ({4})",
                                    Turbidity, Math.Abs(Turbidity - lo) <= Math.Abs(Turbidity - hi) ? "lower" : "upper",
                                    lo, hi, options.TurbidityMin == 0 && options.TurbidityMax == 0
                                                ? "the " + model + " model's domain" : "TurbidityMin/TurbidityMax"));
            }
            if ((Flags & (uint)EstimateFlags.SunMoved) != 0)
            {
                double limit = options.PoorFitSunMovedRad * 180.0 / Math.PI;
                if (givenSun.HasValue)
                    w.Add(string.Format(inv, "sun moved: the refined sun is {0:F1}° from the given one (> PoorFitSunMovedRad {1:F1}°)",
                                        Api.AngleBetween(Sun, givenSun.Value) * 180.0 / Math.PI, limit));
                else
                    w.Add(string.Format(inv, "sun moved: the refined sun is more than PoorFitSunMovedRad {0:F1}° from the given one", limit));
            }
            if (IsPoorFit && w.Count == 0) w.Add(string.Format(inv, "poor fit (flags 0x{0:x})", Flags));
            return w;
        }

        public static EstimateResult Defaults()
        {
            var r = new EstimateResult { StructSize = (uint)Marshal.SizeOf(typeof(EstimateResult)) };
            Api.Check(Native.aerial_estimate_result_defaults(ref r), "aerial_estimate_result_defaults");
            return r;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct TrackerOptions
    {
        public uint StructSize;
        public double ProcessNoisePerSqrtS;  // σ of T's drift after 1 s
        public double MeasurementSigmaMin;   // floor on a frame's σ_T
        public double SkyChangeThreshold;    // mean relative |ΔY| of the probes that counts as a change
        public int ProbeCount;
        public double SunChangeRad;          // re-estimate when the sun moved more
        public double MaxSkipS;              // re-estimate at least this often
        public double LutTolerance;
        public double LutMaxDistanceM;
        public double ObserverHeightM;       // atmosphere of the LUT test
        public int Model;                    // ScatteringModel
        public double ResetSigma;            // a measurement this many σ away restarts the filter

        public static TrackerOptions Defaults()
        {
            var o = new TrackerOptions { StructSize = (uint)Marshal.SizeOf(typeof(TrackerOptions)) };
            Api.Check(Native.aerial_tracker_options_defaults(ref o), "aerial_tracker_options_defaults");
            return o;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct TrackerResult
    {
        public uint StructSize;
        public double Turbidity;             // filtered T (the estimates' attenuation T, = AttenuationTurbidity)
        public double TurbiditySigma;        // filtered 1σ
        public int Estimated;                // bool: this frame was estimated (0: skipped, or no usable sky)
        public int SkyChanged;               // bool: the probes changed (always 1 on the first frame)
        public int LutRebuilt;               // bool: LutTurbidity changed: refill the texture with it
        public double LutTurbidity;          // the T the LUT should hold
        public EstimateResult Estimate;      // this frame's estimate when Estimated (else termination Failure)
        // appended in 0.2.0
        public double AttenuationTurbidity;      // filtered attenuation T (the filter runs on it)
        public double AttenuationTurbiditySigma; // its filtered 1σ

        public bool IsEstimated { get { return Estimated != 0; } }
        public bool IsSkyChanged { get { return SkyChanged != 0; } }
        public bool IsLutRebuilt { get { return LutRebuilt != 0; } }

        public static TrackerResult Defaults()
        {
            var r = new TrackerResult { StructSize = (uint)Marshal.SizeOf(typeof(TrackerResult)) };
            Api.Check(Native.aerial_tracker_result_defaults(ref r), "aerial_tracker_result_defaults");
            return r;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SkyRenderDesc
    {
        public uint StructSize;
        public double Turbidity;
        public Direction Sun;
        public double Exposure;
        public IntPtr Projection;        // const aerial_projection* (NULL: fisheye of the image size)
        // appended in 0.2.0
        public int SkyModel;             // SkyModel. Default Preetham
        public double GroundAlbedo;      // Hosek–Wilkie only. Default 0.2

        public Aerial.SkyModel Model
        {
            get { return (Aerial.SkyModel)SkyModel; }
            set { SkyModel = (int)value; }
        }

        public static SkyRenderDesc Defaults()
        {
            var d = new SkyRenderDesc { StructSize = (uint)Marshal.SizeOf(typeof(SkyRenderDesc)) };
            Api.Check(Native.aerial_sky_render_desc_defaults(ref d), "aerial_sky_render_desc_defaults");
            return d;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct RenderOptions
    {
        public uint StructSize;
        public int Exact;                // bool
        public int ThreadCount;
        public fixed double AirlightRgb[3];
        public IntPtr AirlightRingRgb;   // const float* ring_count×3
        public int AirlightRingCount;
        public IntPtr ViewAzimuth;       // const aerial_image_view*
        public IntPtr Mask;              // const aerial_image_view*
        public double RemoveGammaFloor;
        public fixed double TargetAirlightRgb[3];
        public int RemoveFailBelowFloor; // bool

        public static RenderOptions Defaults()
        {
            var o = new RenderOptions { StructSize = (uint)Marshal.SizeOf(typeof(RenderOptions)) };
            Api.Check(Native.aerial_render_options_defaults(ref o), "aerial_render_options_defaults");
            return o;
        }

        public void SetAirlight(double r, double g, double b)
        {
            fixed (double* p = AirlightRgb) { p[0] = r; p[1] = g; p[2] = b; }
        }

        public void SetTargetAirlight(double r, double g, double b)
        {
            fixed (double* p = TargetAirlightRgb) { p[0] = r; p[1] = g; p[2] = b; }
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct RenderReport
    {
        public uint StructSize;
        public long PixelsProcessed;
        public long PixelsSkipped;
        public double SkipDistanceM;
        public int PixelsBelowFloor;

        public static RenderReport Defaults()
        {
            var r = new RenderReport { StructSize = (uint)Marshal.SizeOf(typeof(RenderReport)) };
            Api.Check(Native.aerial_render_report_defaults(ref r), "aerial_render_report_defaults");
            return r;
        }
    }

    // ------------------------------------------------------------------------------------------
    // Exceptions
    // ------------------------------------------------------------------------------------------
    /// <summary>A failed aerial_* call: the status and aerial_last_error()'s message.</summary>
    public class AerialException : Exception
    {
        public Status Status { get; private set; }
        public string Function { get; private set; }
        public string LibraryMessage { get; private set; }

        public AerialException(Status status, string function, string message)
            : base(string.Format("{0}: {1}: {2}", function, Api.StatusName(status), message))
        {
            Status = status;
            Function = function;
            LibraryMessage = message;
        }

        internal static AerialException Create(Status status, string function, string message)
        {
            switch (status)
            {
                case Status.InvalidArgument: return new AerialInvalidArgumentException(function, message);
                case Status.OutOfDomain: return new AerialOutOfDomainException(function, message);
                case Status.BufferTooSmall: return new AerialBufferTooSmallException(function, message);
                case Status.Io: return new AerialIOException(function, message);
                case Status.NotFound: return new AerialNotFoundException(function, message);
                default: return new AerialException(status, function, message);
            }
        }
    }

    public class AerialInvalidArgumentException : AerialException
    {
        public AerialInvalidArgumentException(string f, string m) : base(Status.InvalidArgument, f, m) { }
    }

    public class AerialOutOfDomainException : AerialException
    {
        public AerialOutOfDomainException(string f, string m) : base(Status.OutOfDomain, f, m) { }
    }

    public class AerialBufferTooSmallException : AerialException
    {
        public AerialBufferTooSmallException(string f, string m) : base(Status.BufferTooSmall, f, m) { }
    }

    public class AerialIOException : AerialException
    {
        public AerialIOException(string f, string m) : base(Status.Io, f, m) { }
    }

    public class AerialNotFoundException : AerialException
    {
        public AerialNotFoundException(string f, string m) : base(Status.NotFound, f, m) { }
    }

    // ------------------------------------------------------------------------------------------
    // Context handle
    // ------------------------------------------------------------------------------------------
    /// <summary>Owns an aerial_context*; released with aerial_context_destroy.</summary>
    public sealed class ContextHandle : SafeHandle
    {
        public ContextHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        protected override bool ReleaseHandle()
        {
            return Native.aerial_context_destroy(handle) == Status.Ok;
        }
    }

    /// <summary>Owns an aerial_tracker*; released with aerial_tracker_destroy.</summary>
    public sealed class TrackerHandle : SafeHandle
    {
        public TrackerHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        protected override bool ReleaseHandle()
        {
            return Native.aerial_tracker_destroy(handle) == Status.Ok;
        }
    }

    /// <summary>Owns an aerial_video*; released with aerial_video_close.</summary>
    public sealed class VideoHandle : SafeHandle
    {
        public VideoHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        protected override bool ReleaseHandle()
        {
            return Native.aerial_video_close(handle) == Status.Ok;
        }
    }

    // ------------------------------------------------------------------------------------------
    // P/Invoke declarations: every function of aerial.h
    // ------------------------------------------------------------------------------------------
    public static class Native
    {
        public const string Library = "aerial"; // libaerial.so / libaerial.dylib / aerial.dll
        public const uint ExpectedAbiVersion = 1;
        public const double LutTurbidityEpsilon = 0.25;   // AERIAL_LUT_TURBIDITY_EPSILON
        public const double SkyTurbidityMin = 1.7;        // AERIAL_SKY_TURBIDITY_MIN
        public const double SkyTurbidityMax = 25.0;       // AERIAL_SKY_TURBIDITY_MAX
        public const double HosekTurbidityMin = 1.0;      // AERIAL_HOSEK_TURBIDITY_MIN
        public const double HosekTurbidityMax = 10.0;     // AERIAL_HOSEK_TURBIDITY_MAX
        public const double DefaultGroundAlbedo = 0.2;    // AERIAL_DEFAULT_GROUND_ALBEDO
        const CallingConvention CC = CallingConvention.Cdecl;

        // status, errors, version
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_status_name(Status status);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_last_error();
        [DllImport(Library, CallingConvention = CC)] public static extern uint aerial_abi_version();
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_version_string();

        // atmosphere
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_scattering_model_from_name(byte[] name, out int model);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_scattering_model_name(int model);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_atmosphere_defaults(ref Atmosphere atmosphere);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_scattering_coefficients(ref Atmosphere atmosphere, double wavelengthNm, out double betaRayleighPerM, out double betaMiePerM);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_visibility_from_turbidity(ref Atmosphere atmosphere, out double visibilityM);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_turbidity_from_visibility(ref Atmosphere atmosphere, double visibilityM, out double turbidity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_weather_class_of(ref Atmosphere atmosphere, out int weatherClass);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_weather_class_name(int weatherClass);

        // sky model
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_luminance_ratio(double turbidity, Direction sun, Direction view, Direction reference, out double ratio);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_xyY(double turbidity, Direction sun, Direction view, [Out] double[] xyY);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_zenith_xyY(double turbidity, double sunZenithRad, [Out] double[] xyY);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_sky_model_name(int skyModel);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_hosek_wilkie_xyz(double turbidity, double groundAlbedo, double sunElevationRad, double viewZenithRad, double gammaRad, [Out] double[] xyz);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_attenuation_turbidity_of_hosek_wilkie(double turbidity, double groundAlbedo, double sunZenithRad, out double attenuationTurbidity);

        // context and cameras
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_options_defaults(ref ContextOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_create(ref ContextOptions options, out ContextHandle context);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_context_create")] public static extern Status aerial_context_create_default(IntPtr nullOptions, out ContextHandle context);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_destroy(IntPtr context);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_set_camera(ContextHandle context, byte[] name);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_set_camera_sensitivity(ContextHandle context, double[] wavelengthNm, double[] rgb, int count, byte[] label);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_load_camera_csv(ContextHandle context, byte[] path);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_camera_name(ContextHandle context, [Out] byte[] buffer, int capacity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_count(out int count);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_get_info(int index, ref CameraInfoNative info);

        // attenuation and LUTs
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_attenuation(ContextHandle context, ref Atmosphere atmosphere, double elevationRad, double[] distanceM, int count, [Out] double[] gammaRgb);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_attenuation")] public static extern Status aerial_attenuation_ptr(IntPtr context, IntPtr atmosphere, double elevationRad, IntPtr distanceM, int count, IntPtr gammaRgb);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_attenuation_reference(ContextHandle context, ref Atmosphere atmosphere, double elevationRad, double[] distanceM, int count, [Out] double[] gammaRgb);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_layout_from_name(byte[] name, out int layout);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_lut_layout_name(int layout);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_desc_defaults(ref LutDesc desc);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_size_bytes(ref LutDesc desc, out ulong sizeBytes);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_fill(ContextHandle context, ref Atmosphere atmosphere, ref LutDesc desc, IntPtr texels, ulong capacityBytes);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_texel_to_params(ref LutDesc desc, double x, double y, out double distanceM, out double rowParameter);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_params_to_uv(ref LutDesc desc, double distanceM, double rowParameter, out double uTex, out double vTex);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_write_exr(ref LutDesc desc, IntPtr texels, byte[] path);

        // images
        [DllImport(Library, CallingConvention = CC)] public static extern int aerial_pixel_format_bytes(int format);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_load(byte[] path, out ImageView image);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_save(byte[] path, ref ImageView image);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_allocate(int width, int height, int format, int transfer, out ImageView image);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_free(ref ImageView image);

        // camera capture (libcamera)
        [DllImport(Library, CallingConvention = CC)] public static extern int aerial_capture_available();
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_capture_camera_count(out int count);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_capture_camera_id(int index, [Out] byte[] buffer, int capacity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_capture_frame(int index, int timeoutMs, out ImageView image);

        // projections
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_from_name(byte[] name, out int kind);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_projection_name(int kind);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_defaults(ref Projection projection);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_load_calibration(ref Projection projection, byte[] path);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_pixel_to_direction(ref Projection projection, double x, double y, out Direction direction, out int valid);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_direction_to_pixel(ref Projection projection, Direction direction, out double x, out double y, out int valid);

        // sun
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_query_defaults(ref SunQuery query);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_position_compute(ref SunQuery query, ref SunPosition position);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_position_defaults(ref SunPosition position);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_airlight_ring_estimate(ref ImageView sky, ref Projection projection, double bandRad, double percentile, int ringCount, [Out] float[] ringRgb);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_parse_utc(byte[] text, out double unixTimeS);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_detect(ref ImageView sky, ref Projection projection, out Direction sun, out double confidence);

        // estimation
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_estimate_options_defaults(ref EstimateOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_estimate_result_defaults(ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_estimate_turbidity(ref ImageView sky, ref Projection projection, Direction sun, ref EstimateOptions options, ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_estimate_turbidity_samples(Direction[] directions, double[] luminance, int count, Direction sun, ref EstimateOptions options, ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_airlight_estimate(ref ImageView sky, ref Projection projection, double bandRad, double percentile, [Out] double[] airlightRgb);

        // video: the turbidity tracker and frame sources
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_options_defaults(ref TrackerOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_create(ContextHandle context, ref TrackerOptions options, out TrackerHandle tracker);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_tracker_create")] public static extern Status aerial_tracker_create_default(ContextHandle context, IntPtr nullOptions, out TrackerHandle tracker);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_destroy(IntPtr tracker);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_result_defaults(ref TrackerResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_update(TrackerHandle tracker, ref ImageView frame, ref Projection projection, Direction sun, double timeS, ref EstimateOptions options, ref TrackerResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_open(byte[] source, out VideoHandle video);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_close(IntPtr video);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_fps(VideoHandle video, out double fps);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_read(VideoHandle video, ref ImageView image, out int hasFrame);

        // sky synthesis
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_render_desc_defaults(ref SkyRenderDesc desc);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_render(ref SkyRenderDesc desc, ref ImageView image, out double luminanceMax);

        // CPU rendering
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_options_defaults(ref RenderOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_report_defaults(ref RenderReport report);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_apply(ContextHandle context, ref Atmosphere atmosphere, ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions options, ref RenderReport report);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_remove(ContextHandle context, ref Atmosphere atmosphere, ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions options, ref RenderReport report);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_transfer(ContextHandle context, ref Atmosphere from, ref Atmosphere to, ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions options, ref RenderReport report);
    }

    // ------------------------------------------------------------------------------------------
    // Safe layer
    // ------------------------------------------------------------------------------------------
    public static class Api
    {
        public static string Utf8(IntPtr s)
        {
            if (s == IntPtr.Zero) return null;
            int n = 0;
            while (Marshal.ReadByte(s, n) != 0) ++n;
            var bytes = new byte[n];
            Marshal.Copy(s, bytes, 0, n);
            return Encoding.UTF8.GetString(bytes);
        }

        public static byte[] Utf8(string s)
        {
            if (s == null) return null;
            var b = Encoding.UTF8.GetBytes(s);
            var z = new byte[b.Length + 1];
            Array.Copy(b, z, b.Length);
            return z;
        }

        internal static unsafe string Utf8Fixed(byte* p, int capacity)
        {
            int n = 0;
            while (n < capacity && p[n] != 0) ++n;
            var bytes = new byte[n];
            for (int i = 0; i < n; ++i) bytes[i] = p[i];
            return Encoding.UTF8.GetString(bytes);
        }

        public static string LastError() { return Utf8(Native.aerial_last_error()); }
        public static string StatusName(Status s) { return Utf8(Native.aerial_status_name(s)); }
        public static string VersionString { get { return Utf8(Native.aerial_version_string()); } }
        public static uint AbiVersion { get { return Native.aerial_abi_version(); } }

        /// <summary>Throws the status's exception (with aerial_last_error()) unless Ok.</summary>
        public static void Check(Status status, string function)
        {
            if (status != Status.Ok) throw AerialException.Create(status, function, LastError());
        }

        public static void ScatteringCoefficients(Atmosphere atmosphere, double wavelengthNm,
                                                  out double betaRayleighPerM, out double betaMiePerM)
        {
            Check(Native.aerial_scattering_coefficients(ref atmosphere, wavelengthNm, out betaRayleighPerM,
                                                        out betaMiePerM), "aerial_scattering_coefficients");
        }

        public static double VisibilityM(Atmosphere atmosphere)
        {
            double v;
            Check(Native.aerial_visibility_from_turbidity(ref atmosphere, out v), "aerial_visibility_from_turbidity");
            return v;
        }

        public static double TurbidityFromVisibility(Atmosphere atmosphere, double visibilityM)
        {
            double t;
            Check(Native.aerial_turbidity_from_visibility(ref atmosphere, visibilityM, out t),
                  "aerial_turbidity_from_visibility");
            return t;
        }

        public static ulong LutSizeBytes(LutDesc desc)
        {
            ulong n;
            Check(Native.aerial_lut_size_bytes(ref desc, out n), "aerial_lut_size_bytes");
            return n;
        }

        public static void LutParamsToUv(LutDesc desc, double distanceM, double rowParameter,
                                         out double u, out double v)
        {
            Check(Native.aerial_lut_params_to_uv(ref desc, distanceM, rowParameter, out u, out v),
                  "aerial_lut_params_to_uv");
        }

        /// <summary>"preetham" or "hosek-wilkie"; null for an unknown value.</summary>
        public static string SkyModelName(SkyModel model) { return Utf8(Native.aerial_sky_model_name((int)model)); }

        /// <summary>Hosek–Wilkie 2012 F·L_M of X, Y, Z (Y·683 is cd/m²) at view zenith θ and angle γ
        /// to the sun, for a sun elevation η (SPEC §6). AerialOutOfDomainException outside the domain.</summary>
        public static double[] HosekWilkieXyz(double turbidity, double groundAlbedo, double sunElevationRad,
                                              double viewZenithRad, double gammaRad)
        {
            var xyz = new double[3];
            Check(Native.aerial_sky_hosek_wilkie_xyz(turbidity, groundAlbedo, sunElevationRad, viewZenithRad, gammaRad, xyz),
                  "aerial_sky_hosek_wilkie_xyz");
            return xyz;
        }

        /// <summary>The Preetham T of a Hosek–Wilkie sky (an estimate's AttenuationTurbidity).</summary>
        public static double AttenuationTurbidityOfHosekWilkie(double turbidity, double groundAlbedo, double sunZenithRad)
        {
            double t;
            Check(Native.aerial_attenuation_turbidity_of_hosek_wilkie(turbidity, groundAlbedo, sunZenithRad, out t),
                  "aerial_attenuation_turbidity_of_hosek_wilkie");
            return t;
        }

        /// <summary>Great-circle angle (rad) between two directions.</summary>
        public static double AngleBetween(Direction a, Direction b)
        {
            double c = Math.Sin(a.ZenithRad) * Math.Sin(b.ZenithRad) * Math.Cos(a.AzimuthRad - b.AzimuthRad)
                     + Math.Cos(a.ZenithRad) * Math.Cos(b.ZenithRad);
            return Math.Acos(Math.Max(-1.0, Math.Min(1.0, c)));
        }

        /// <summary>Estimate T from a sky frame (aerial_estimate_turbidity). The projection's size
        /// must match the frame. Throws on failure (Status.NotConverged: the fit gave up).</summary>
        public static Estimate EstimateTurbidity(ImageView sky, Projection projection, Direction sun, EstimateOptions options)
        {
            var r = EstimateResult.Defaults();
            Check(Native.aerial_estimate_turbidity(ref sky, ref projection, sun, ref options, ref r), "aerial_estimate_turbidity");
            return new Estimate(r, options, sun);
        }

        /// <summary>Estimate T from explicit samples: directions and relative luminances (any
        /// positive scale), e.g. a sky scanner's.</summary>
        public static Estimate EstimateTurbiditySamples(Direction[] directions, double[] luminance, Direction sun,
                                                        EstimateOptions options)
        {
            if (directions == null) throw new ArgumentNullException("directions");
            if (luminance == null || luminance.Length != directions.Length)
                throw new ArgumentException("luminance must hold one value per direction", "luminance");
            var r = EstimateResult.Defaults();
            Check(Native.aerial_estimate_turbidity_samples(directions, luminance, directions.Length, sun, ref options, ref r),
                  "aerial_estimate_turbidity_samples");
            return new Estimate(r, options, sun);
        }

        public static Estimate EstimateTurbiditySamples(Direction[] directions, double[] luminance, Direction sun)
        {
            return EstimateTurbiditySamples(directions, luminance, sun, EstimateOptions.Defaults());
        }

        public static SunPosition SunPosition(SunQuery query)
        {
            var p = new SunPosition { StructSize = (uint)Marshal.SizeOf(typeof(SunPosition)) };
            Check(Native.aerial_sun_position_compute(ref query, ref p), "aerial_sun_position_compute");
            return p;
        }

        public struct CameraInfo
        {
            public string Name, Source;
            public double WavelengthMinNm, WavelengthMaxNm;
        }

        public static unsafe CameraInfo[] Cameras()
        {
            int n;
            Check(Native.aerial_camera_count(out n), "aerial_camera_count");
            var list = new CameraInfo[n];
            for (int i = 0; i < n; ++i)
            {
                var info = new CameraInfoNative { StructSize = (uint)Marshal.SizeOf(typeof(CameraInfoNative)) };
                Check(Native.aerial_camera_get_info(i, ref info), "aerial_camera_get_info");
                list[i] = new CameraInfo
                {
                    Name = Utf8Fixed(info.Name, 64),
                    Source = Utf8Fixed(info.Source, 192),
                    WavelengthMinNm = info.WavelengthMinNm,
                    WavelengthMaxNm = info.WavelengthMaxNm,
                };
            }
            return list;
        }
    }

    /// <summary>The result of an estimate with what the safe layer adds: the sky model as an enum
    /// and the poor-fit Warnings (one string per reason; empty for a trusted fit). Result is the
    /// aerial_estimate_result itself.</summary>
    public sealed class Estimate
    {
        public EstimateResult Result { get; private set; }
        public IList<string> Warnings { get; private set; }

        public Estimate(EstimateResult result, EstimateOptions options, Direction? givenSun)
        {
            Result = result;
            Warnings = result.GetWarnings(options, givenSun).AsReadOnly();
        }

        public SkyModel SkyModel { get { return Result.Model; } }
        public double Turbidity { get { return Result.Turbidity; } }                 // the model's own T
        public double TurbiditySigma { get { return Result.TurbiditySigma; } }
        public double AttenuationTurbidity { get { return Result.AttenuationTurbidity; } } // drives Γ, LUTs, apply
        public double AttenuationTurbiditySigma { get { return Result.AttenuationTurbiditySigma; } }
        public double GroundAlbedo { get { return Result.GroundAlbedo; } }
        public double ResidualRms { get { return Result.ResidualRms; } }
        public double ModelSigma { get { return Result.ModelSigma; } }
        public int SamplesUsed { get { return Result.SamplesUsed; } }
        public int Inliers { get { return Result.Inliers; } }
        public int CircumsolarExcluded { get { return Result.CircumsolarExcluded; } }
        public Termination Termination { get { return (Termination)Result.Termination; } }
        public EstimateFlags Flags { get { return (EstimateFlags)Result.Flags; } }
        public Direction Sun { get { return Result.Sun; } }
        public bool IsPoorFit { get { return Result.IsPoorFit; } }
    }

    /// <summary>An aerial_context: spectral grid + camera sensitivity. Compute calls may run
    /// concurrently; SetCamera* change it and need external synchronisation.</summary>
    public sealed class Context : IDisposable
    {
        readonly ContextHandle handle;

        public Context() : this(ContextOptions.Defaults()) { }

        public Context(ContextOptions options)
        {
            Api.Check(Native.aerial_context_create(ref options, out handle), "aerial_context_create");
        }

        public Context(string camera) : this()
        {
            try { SetCamera(camera); }
            catch { Dispose(); throw; }
        }

        public ContextHandle Handle
        {
            get
            {
                if (handle == null || handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Aerial.Context");
                return handle;
            }
        }

        public void Dispose() { if (handle != null) handle.Dispose(); }

        public void SetCamera(string name)
        {
            Api.Check(Native.aerial_context_set_camera(Handle, Api.Utf8(name)), "aerial_context_set_camera");
        }

        public void LoadCameraCsv(string path)
        {
            Api.Check(Native.aerial_context_load_camera_csv(Handle, Api.Utf8(path)), "aerial_context_load_camera_csv");
        }

        /// <summary>rgb: count×3 interleaved r,g,b.</summary>
        public void SetCameraSensitivity(double[] wavelengthNm, double[] rgb, string label = null)
        {
            if (wavelengthNm == null) throw new ArgumentNullException("wavelengthNm");
            if (rgb == null || rgb.Length != 3 * wavelengthNm.Length)
                throw new ArgumentException("rgb must hold 3 values per wavelength", "rgb");
            Api.Check(Native.aerial_context_set_camera_sensitivity(Handle, wavelengthNm, rgb, wavelengthNm.Length,
                                                                   Api.Utf8(label)),
                      "aerial_context_set_camera_sensitivity");
        }

        public string CameraName
        {
            get
            {
                var buf = new byte[1024];
                Api.Check(Native.aerial_context_camera_name(Handle, buf, buf.Length), "aerial_context_camera_name");
                int n = Array.IndexOf(buf, (byte)0);
                return Encoding.UTF8.GetString(buf, 0, n < 0 ? buf.Length : n);
            }
        }

        /// <summary>Γ_c(s) (Eq. 17) for each distance: returns distances.Length×3 values.</summary>
        public double[] Attenuation(Atmosphere atmosphere, double[] distancesM, double elevationRad = 0.0)
        {
            if (distancesM == null) throw new ArgumentNullException("distancesM");
            var g = new double[3 * distancesM.Length];
            Api.Check(Native.aerial_attenuation(Handle, ref atmosphere, elevationRad, distancesM, distancesM.Length, g),
                      "aerial_attenuation");
            return g;
        }

        public double[] AttenuationReference(Atmosphere atmosphere, double[] distancesM, double elevationRad = 0.0)
        {
            if (distancesM == null) throw new ArgumentNullException("distancesM");
            var g = new double[3 * distancesM.Length];
            Api.Check(Native.aerial_attenuation_reference(Handle, ref atmosphere, elevationRad, distancesM,
                                                          distancesM.Length, g), "aerial_attenuation_reference");
            return g;
        }

        /// <summary>Fill an RGBA32F LUT into a float array (4 floats per texel, row-major).</summary>
        public float[] LutFill(LutDesc desc, Atmosphere atmosphere)
        {
            if (desc.TexelFormat != (int)TexelFormat.Rgba32F)
                throw new ArgumentException("LutFill(float[]) needs TexelFormat.Rgba32F; use LutFillRaw for half", "desc");
            var texels = new float[Api.LutSizeBytes(desc) / 4];
            LutFill(desc, atmosphere, texels);
            return texels;
        }

        /// <summary>Fill a LUT into a caller array; its byte size is the capacity checked by the library.</summary>
        public void LutFill<T>(LutDesc desc, Atmosphere atmosphere, T[] texels) where T : struct
        {
            if (texels == null) throw new ArgumentNullException("texels");
            var pin = GCHandle.Alloc(texels, GCHandleType.Pinned);
            try
            {
                ulong capacity = (ulong)texels.Length * (ulong)Marshal.SizeOf(typeof(T));
                Api.Check(Native.aerial_lut_fill(Handle, ref atmosphere, ref desc, pin.AddrOfPinnedObject(), capacity),
                          "aerial_lut_fill");
            }
            finally { pin.Free(); }
        }
    }

    /// <summary>Tracks T over a video (aerial_tracker): a scalar Kalman filter over per-frame
    /// estimates that skips frames whose probes and sun did not change and says when the
    /// attenuation LUT must be refilled (TrackerResult.LutRebuilt, LutTurbidity). The native
    /// tracker is not thread-safe: Update is serialised with a lock.</summary>
    public sealed class Tracker : IDisposable
    {
        readonly TrackerHandle handle;
        readonly object gate = new object();

        /// <summary>The tracker copies the context's camera response (the context may be
        /// disposed afterwards).</summary>
        public Tracker(Context context) : this(context, TrackerOptions.Defaults()) { }

        public Tracker(Context context, TrackerOptions options)
        {
            if (context == null) throw new ArgumentNullException("context");
            Api.Check(Native.aerial_tracker_create(context.Handle, ref options, out handle), "aerial_tracker_create");
        }

        public TrackerHandle Handle
        {
            get
            {
                if (handle == null || handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Aerial.Tracker");
                return handle;
            }
        }

        public void Dispose() { if (handle != null) handle.Dispose(); }

        /// <summary>Feed one frame taken at timeS (seconds, non-decreasing). The projection's size
        /// must match the frame. Throws AerialException (Status.NoData) until a first frame with
        /// a usable sky; AerialInvalidArgumentException when timeS decreases.</summary>
        public TrackerResult Update(ImageView frame, Projection projection, Direction sun, double timeS,
                                    EstimateOptions options)
        {
            var r = TrackerResult.Defaults();
            lock (gate)
            {
                Api.Check(Native.aerial_tracker_update(Handle, ref frame, ref projection, sun, timeS, ref options, ref r),
                          "aerial_tracker_update");
            }
            return r;
        }

        public TrackerResult Update(ImageView frame, Projection projection, Direction sun, double timeS)
        {
            return Update(frame, projection, sun, timeS, EstimateOptions.Defaults());
        }

        /// <summary>A linear RGB32F frame (width×height×3 floats, row-major) seen through the
        /// default fisheye-equidistant projection of its size.</summary>
        public TrackerResult Update(float[] rgb, int width, int height, Direction sun, double timeS)
        {
            if (rgb == null) throw new ArgumentNullException("rgb");
            if (width <= 0 || height <= 0 || rgb.Length != (long)width * height * 3)
                throw new ArgumentException("rgb must hold width×height×3 floats", "rgb");
            var projection = Projection.Defaults();
            projection.Width = width;
            projection.Height = height;
            var pin = GCHandle.Alloc(rgb, GCHandleType.Pinned);
            try
            {
                var frame = new ImageView
                {
                    Data = pin.AddrOfPinnedObject(), Width = width, Height = height, StrideBytes = 12L * width,
                    Format = (int)PixelFormat.Rgb32F, Transfer = (int)TransferFunction.Linear,
                };
                return Update(frame, projection, sun, timeS);
            }
            finally { pin.Free(); }
        }
    }

    /// <summary>One frame read from a Video: rows packed (StrideBytes = Width × bytes per pixel).</summary>
    public sealed class VideoFrame
    {
        public int Width, Height;
        public PixelFormat Format;
        public TransferFunction Transfer;
        public byte[] Pixels;
    }

    /// <summary>Frames from a video file (OpenCV videoio) or an image sequence given as a glob
    /// pattern with * or ? (expanded and sorted).</summary>
    public sealed class Video : IDisposable
    {
        readonly VideoHandle handle;

        public Video(string source)
        {
            if (source == null) throw new ArgumentNullException("source");
            Api.Check(Native.aerial_video_open(Api.Utf8(source), out handle), "aerial_video_open");
        }

        public VideoHandle Handle
        {
            get
            {
                if (handle == null || handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Aerial.Video");
                return handle;
            }
        }

        public void Dispose() { if (handle != null) handle.Dispose(); }

        /// <summary>Frames per second of a video file, 0 when unknown (image sequences).</summary>
        public double Fps
        {
            get
            {
                double fps;
                Api.Check(Native.aerial_video_fps(Handle, out fps), "aerial_video_fps");
                return fps;
            }
        }

        /// <summary>The next frame (a managed copy), or false at the end.</summary>
        public bool Read(out VideoFrame frame)
        {
            frame = null;
            var v = new ImageView();
            int has;
            Api.Check(Native.aerial_video_read(Handle, ref v, out has), "aerial_video_read");
            if (has == 0) return false;
            try
            {
                int row = v.Width * Native.aerial_pixel_format_bytes(v.Format);
                var pixels = new byte[(long)row * v.Height];
                for (int y = 0; y < v.Height; ++y)
                    Marshal.Copy(new IntPtr(v.Data.ToInt64() + y * v.StrideBytes), pixels, y * row, row);
                frame = new VideoFrame
                {
                    Width = v.Width, Height = v.Height, Format = (PixelFormat)v.Format,
                    Transfer = (TransferFunction)v.Transfer, Pixels = pixels,
                };
            }
            finally { Native.aerial_image_free(ref v); }
            return true;
        }
    }
}
