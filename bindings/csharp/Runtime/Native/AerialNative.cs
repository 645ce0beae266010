// AerialNative.cs — C# P/Invoke binding of libaerial (capi/include/aerial/aerial.h), for .NET, Mono
// and Unity: the blittable mirrors of the header's structs, the exceptions, the SafeHandles and
// Aerial.Native, which declares every function of the header. AerialApi.cs is the safe layer over
// it (no `unsafe` needed by callers). This assembly (Aerial.asmdef) is the only one compiled with
// unsafe code: the fixed-size arrays of the C structs are `fixed` buffers.
//
// ABI rules followed here (docs/conventions.md "C ABI"): structs are blittable and laid out sequentially like the C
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
        Busy = 12,        // a tracker or video used by a second thread at once, or a context changed while in use
    }

    public enum ScatteringModel { Morales2014 = 0, Zhao = 1, Preetham1999 = 2 }
    public enum WeatherClass { ExceptionallyClear = 0, VeryClear = 1, Clear = 2, LightHaze = 3, Haze = 4, Fog = 5 }
    public enum LutLayout { Distance = 0, DistanceTurbidity = 1, DistanceElevation = 2 }
    public enum TexelFormat { Rgba32F = 0, Rgba16F = 1 }
    public enum LutRowOrder { TopDown = 0, BottomUp = 1 }
    /// <summary>aerial_exr_compression (ImageSaveOptions.ExrCompression): all lossless.</summary>
    public enum ExrCompression { None = 0, Rle = 1, Zips = 2, Zip = 3, Piz = 4 }
    public enum PixelFormat { Rgb8 = 0, Rgba8 = 1, Bgr8 = 2, Rgb32F = 3, Rgba32F = 4, R32F = 5, R8 = 6 }
    public enum TransferFunction { Linear = 0, Srgb = 1 }
    public enum ProjectionKind
    {
        FisheyeEquidistant = 0, FisheyeEquisolid = 1, Equirectangular = 2, KannalaBrandt = 3,
        FisheyePolynomial = 4,  // r = RadiusPx·(c1θ + c2θ² + … + c6θ⁶): SetRadialPolynomial
        Pinhole = 5,            // OpenCV pinhole: CameraMatrix and Distortion = (k1, k2, p1, p2)
    }
    public enum RobustMode { Auto = 0, Off = 1, Ransac = 2 }
    public enum Termination { Converged = 0, NoConvergence = 1, Failure = 2 }
    /// <summary>aerial_sky_model: the sky model an estimate fits or a sky render draws.</summary>
    public enum SkyModel { Preetham = 0, HosekWilkie = 1 }

    /// <summary>aerial_response_mode (EstimateOptions.Response): how a frame's values relate to
    /// luminance. Auto fits the exponent p for 8-bit frames and holds ResponseExponent for float
    /// frames and explicit samples; Held: value ∝ luminance^ResponseExponent after the frame's
    /// transfer is decoded; FitExponent fits p in [0.2, 3] with T.</summary>
    public enum ResponseMode { Auto = 0, Held = 1, FitExponent = 2 }

    /// <summary>aerial_response_kind: a camera profile's inverse response.</summary>
    public enum ResponseKind { Linear = 0, Srgb = 1, Gamma = 2, Table = 3 }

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
        NoStructure = 0x200,  // the sky has no usable structure (uniform, noise, too few directions): σ = inf
        ResponseFitted = 0x400, // the response exponent p was fitted with T
        NotSeparable = 0x800,   // |corr(T, p)| > ResponseSeparableCorrelation or p on a bound: PoorFit too
        NearBound = 0x1000,     // T within one σ of a bound of the fitted range: PoorFit too
        SunMismatch = 0x2000,   // a far sun fits with < SunMismatchCostRatio of the residual: PoorFit too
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
        public int ScatteringModel;       // ScatteringModel

        public static Atmosphere Defaults()
        {
            Loader.EnsureLoaded();
            var a = new Atmosphere { StructSize = (uint)Marshal.SizeOf(typeof(Atmosphere)) };
            Api.Check(Native.aerial_atmosphere_defaults(ref a), "aerial_atmosphere_defaults");
            return a;
        }

        public static Atmosphere Create(double turbidity, double observerHeightM = 0.0,
                                        Aerial.ScatteringModel model = Aerial.ScatteringModel.Morales2014)
        {
            var a = Defaults();
            a.Turbidity = turbidity;
            a.ObserverHeightM = observerHeightM;
            a.ScatteringModel = (int)model;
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
        /// <summary>Pixel limit of the image decoders for loads through this context
        /// (Image.Load(path, context), new Video(source, context)); 0 = the default 2^27
        /// (AERIAL_DEFAULT_MAX_IMAGE_PIXELS, also the limit without a context); at most 2^32.</summary>
        public long MaxImagePixels;

        public static ContextOptions Defaults()
        {
            Loader.EnsureLoaded();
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
        public int RowOrder;             // LutRowOrder: 0 top-down (default), 1 bottom-up

        public static LutDesc Defaults()
        {
            Loader.EnsureLoaded();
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
        // appended for the camera geometry
        public fixed double CenterOffsetPx[2]; // fisheye kinds: optical centre − image centre (x right, y down). Default (0, 0)
        public double RadiusPx;          // fisheye kinds: image-circle radius in pixels; 0 = min(W,H)/2. Default 0
        public fixed double RadialPolynomial[6]; // fisheye polynomial: c1..c6 of r/RadiusPx = Σ c_k θ^k; c1 > 0
        public int Mirrored;             // bool: the image is a map of the sky (east right of north). Default 0

        /// <summary>Kannala–Brandt K, row-major (fx 0 cx; 0 fy cy; 0 0 1): 9 values.</summary>
        public double[] GetCameraMatrix() { fixed (double* p = CameraMatrix) return Api.CopyOut(p, 9); }
        public void SetCameraMatrix(double[] k) { fixed (double* p = CameraMatrix) Api.CopyIn(k, p, 9, "k"); }
        /// <summary>Kannala–Brandt D (k1..k4): 4 values.</summary>
        public double[] GetDistortion() { fixed (double* p = Distortion) return Api.CopyOut(p, 4); }
        public void SetDistortion(double[] d) { fixed (double* p = Distortion) Api.CopyIn(d, p, 4, "d"); }
        /// <summary>Camera→world (ENU-up) rotation, row-major: 9 values.</summary>
        public double[] GetRotation() { fixed (double* p = Rotation) return Api.CopyOut(p, 9); }
        public void SetRotation(double[] r) { fixed (double* p = Rotation) Api.CopyIn(r, p, 9, "r"); }
        /// <summary>Fisheye optical centre − image centre in pixels (x right, y down): 2 values.</summary>
        public double[] GetCenterOffsetPx() { fixed (double* p = CenterOffsetPx) return Api.CopyOut(p, 2); }
        public void SetCenterOffsetPx(double x, double y) { fixed (double* p = CenterOffsetPx) { p[0] = x; p[1] = y; } }
        /// <summary>FisheyePolynomial's c1..c6 (r/RadiusPx = Σ c_k θ^k): 6 values.</summary>
        public double[] GetRadialPolynomial() { fixed (double* p = RadialPolynomial) return Api.CopyOut(p, 6); }
        public void SetRadialPolynomial(double[] c) { fixed (double* p = RadialPolynomial) Api.CopyIn(c, p, 6, "c"); }
        /// <summary>Mirrored as a bool: true when the image is a map of the sky (east right of
        /// north), not the sky seen from below.</summary>
        public bool IsMirrored
        {
            get { return Mirrored != 0; }
            set { Mirrored = value ? 1 : 0; }
        }

        /// <summary>The defaults (fisheye-equidistant, 180°, zenith up) for a frame of this size.</summary>
        public static Projection Create(int width, int height, ProjectionKind kind = ProjectionKind.FisheyeEquidistant)
        {
            var p = Defaults();
            p.Width = width;
            p.Height = height;
            p.Kind = (int)kind;
            return p;
        }

        public static Projection Defaults()
        {
            Loader.EnsureLoaded();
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
            Loader.EnsureLoaded();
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

    /// <summary>aerial_sun_fix: a frame's time by its own clock and the sun's pixel in it.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct SunFix
    {
        public double UnixTimeS;         // the frame's time by its own clock (UTC seconds as it reads them)
        public double X;                 // the sun's pixel (pixel centres at integer + 0.5)
        public double Y;
        public SunFix(double unixTimeS, double x, double y) { UnixTimeS = unixTimeS; X = x; Y = y; }
    }

    /// <summary>aerial_sun_fit_options (aerial_projection_fit_to_sun).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct SunFitOptions
    {
        public uint StructSize;
        public double LatitudeDeg;       // [-90, 90], north positive
        public double LongitudeDeg;      // [-180, 180], east positive
        public double ElevationM;        // observer elevation. Default 0
        public int Width;                // the frames' size in pixels
        public int Height;
        public int MaxClockOffsetH;      // whole-hour clock offsets searched, [0, 24]. Default 14

        public static SunFitOptions Defaults()
        {
            Loader.EnsureLoaded();
            var o = new SunFitOptions { StructSize = (uint)Marshal.SizeOf(typeof(SunFitOptions)) };
            Api.Check(Native.aerial_sun_fit_options_defaults(ref o), "aerial_sun_fit_options_defaults");
            return o;
        }
    }

    /// <summary>aerial_sky_mask_options (aerial_sky_mask_compute).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct SkyMaskOptions
    {
        public uint StructSize;
        public double DarkRatio;          // below this fraction of the ring's upper-quartile Y: not sky. Default 0.2
        public double FoliageRatio;       // G above this times max(R, B), linear: not sky. Default 1.4
        public double BlueRatio;          // a dark pixel with B above this times max(R, G) is still sky. Default 1.1
        public double MinSkyFraction;     // a series: sky in at least this fraction of the frames. Default 0.5
        public int MarginPx;              // occluders grown by this many pixels. Default 2
        public double MinElevationRad;    // below: not sky. Default 0
        public fixed double LuminanceWeights[3];  // Y row of the camera RGB→XYZ matrix. Default Rec.709

        public static SkyMaskOptions Defaults()
        {
            Loader.EnsureLoaded();
            var o = new SkyMaskOptions { StructSize = (uint)Marshal.SizeOf(typeof(SkyMaskOptions)) };
            Api.Check(Native.aerial_sky_mask_options_defaults(ref o), "aerial_sky_mask_options_defaults");
            return o;
        }
    }

    /// <summary>aerial_sun_fit_result (aerial_projection_fit_to_sun).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct SunFitResult
    {
        public uint StructSize;
        public int ClockOffsetH;         // hours to add to the frames' clock to get UTC
        public double PixelsPerRad;      // k of r = k·θ
        public double RmsPx;             // RMS distance of the predicted sun from the fixes
        public double RmsRad;            // the same as an angle
        public long FixCount;            // the fixes used

        public static SunFitResult Defaults()
        {
            Loader.EnsureLoaded();
            var r = new SunFitResult { StructSize = (uint)Marshal.SizeOf(typeof(SunFitResult)) };
            Api.Check(Native.aerial_sun_fit_result_defaults(ref r), "aerial_sun_fit_result_defaults");
            return r;
        }
    }

    /// <summary>aerial_camera_profile_info (aerial_camera_profile_describe; Aerial.CameraProfile.Info).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct CameraProfileInfo
    {
        public uint StructSize;
        public int Version;              // the file's "aerial_camera_profile"
        public int HasResponse;          // bool
        public int ResponseKind;         // ResponseKind (Linear when HasResponse is 0)
        public double ResponseExponent;  // Gamma's exponent; 1 otherwise
        public long ResponseTableCount;  // Table: N per channel; 0 otherwise
        public IntPtr ResponseTableRed;  // const double*, N values, owned by the profile (Table; else zero)
        public IntPtr ResponseTableGreen;
        public IntPtr ResponseTableBlue;
        public double BlackLevel;
        public double SaturationLevel;
        public int HasSaturationLevel;   // bool
        public int HasVignetting;        // bool
        public fixed double VignettingCenterPx[2];
        public double VignettingRadiusPx;
        public fixed double VignettingCoefficients[3]; // a2, a4, a6
        public int HasGeometry;          // bool
        public int HasExposure;          // bool
        public double ExposureTimeS;     // NaN when not given
        public double ExposureIso;
        public double ExposureFNumber;

        /// <summary>a2, a4, a6 of the vignetting gain 1 + a2ρ² + a4ρ⁴ + a6ρ⁶.</summary>
        public double[] GetVignettingCoefficients() { fixed (double* p = VignettingCoefficients) return Api.CopyOut(p, 3); }
        public double[] GetVignettingCenterPx() { fixed (double* p = VignettingCenterPx) return Api.CopyOut(p, 2); }
        /// <summary>The pointer of a channel's table (IntPtr.Zero unless Table).</summary>
        public IntPtr ResponseTablePointer(int channel)
        {
            if (channel < 0 || channel > 2) throw new ArgumentOutOfRangeException("channel");
            return channel == 0 ? ResponseTableRed : channel == 1 ? ResponseTableGreen : ResponseTableBlue;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct EstimateOptions
    {
        public uint StructSize;
        public long SampleCount;
        public ulong Seed;
        public int RobustMode;           // RobustMode
        public long RansacIterations;
        public double RansacThreshold;
        public int RefineSun;            // RefineSunMode (set it through RefineSunMode): 0 off, 1 full, 2 azimuth only
        public double MinElevationRad;
        public double SunExclusionRad;
        public double SaturationLevel;
        public double DarkLevel;
        public double TurbidityMin;      // 0 (default): the sky model's bound (Preetham 1.7, Hosek–Wilkie 1)
        public double TurbidityMax;      // 0 (default): the sky model's bound (Preetham 25, Hosek–Wilkie 10)
        public fixed double LuminanceWeights[3];
        public IntPtr SkyMask;           // const aerial_image_view* (optional; Api.EstimateTurbidity's skyMask sets it)
        // appended in 0.2.0
        public int SkyModel;             // SkyModel. Default Preetham
        public double GroundAlbedo;      // Hosek–Wilkie's ground albedo, [0, 1]. Default 0.2
        public double SunSearchRad;      // RefineSun: coarse sun search radius. Default 25°
        public double CircumsolarRad;    // samples this close to the sun are not fitted. Default 10°
        public double PoorFitResidualRms;    // PoorFit above this RMS log residual. Default 0.2
        public double PoorFitInlierFraction; // PoorFit below this inlier fraction. Default 0.5
        public double PoorFitSunMovedRad;    // PoorFit when the refined sun moved more. Default 20°
        // appended for the camera response
        public int ResponseMode;         // ResponseMode (set it through Response). Default Auto
        public double ResponseExponent;  // p with ResponseMode.Held, in [0.2, 3]. Default 1 (linear)
        // appended for camera profiles
        public IntPtr CameraProfile;     // const aerial_camera_profile* (Aerial.CameraProfile.Pointer); NULL: none

        /// <summary>ResponseMode as the enum.</summary>
        public Aerial.ResponseMode Response
        {
            get { return (Aerial.ResponseMode)ResponseMode; }
            set { ResponseMode = (int)value; }
        }

        /// <summary>SkyModel as the enum.</summary>
        public Aerial.SkyModel Model
        {
            get { return (Aerial.SkyModel)SkyModel; }
            set { SkyModel = (int)value; }
        }

        /// <summary>The weights of R, G, B in the luminance Y that is fitted (3 values).</summary>
        public double[] GetLuminanceWeights() { fixed (double* p = LuminanceWeights) return Api.CopyOut(p, 3); }
        public void SetLuminanceWeights(double r, double g, double b)
        {
            fixed (double* p = LuminanceWeights) { p[0] = r; p[1] = g; p[2] = b; }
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
            Loader.EnsureLoaded();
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
        public long Iterations;
        public double InitialCost;
        public double FinalCost;
        public long SamplesUsed;
        public long Inliers;
        public int RobustUsed;           // bool
        public uint Flags;               // EstimateFlags
        public Direction Sun;
        public fixed double AirlightRgb[3];
        // appended in 0.2.0
        public int SkyModel;             // SkyModel fitted
        public long CircumsolarExcluded; // samples left out within CircumsolarRad of the sun
        public double GroundAlbedo;      // the albedo assumed (Hosek–Wilkie)
        public double AttenuationTurbidity;      // the T that drives Γ, LUTs and apply (= Turbidity for Preetham)
        public double AttenuationTurbiditySigma; // its 1σ
        public double ResidualRms;       // RMS log-luminance residual over the inliers
        public double ModelSigma;        // model-error scale beyond the input's noise
        // appended for the camera response and the sigma's parts
        public double ResponseExponent;  // p: fitted (flag ResponseFitted) or as held
        public double ResponseExponentSigma;        // its 1σ; 0 when held
        public double TurbidityResponseCorrelation; // corr(T, p) of the fit; 0 when p is held
        public double TurbiditySigmaFit; // σ_T from the fit's curvature alone
        public double TurbiditySigmaSky; // σ_T from a sector jackknife (NaN when the model fits within the noise); TurbiditySigma is the larger
        public double SunMismatchCostRatio; // best far sun's mean squared residual / the fitted sun's (1: none better)

        public bool IsResponseFitted { get { return (Flags & (uint)EstimateFlags.ResponseFitted) != 0; } }
        public Aerial.SkyModel Model { get { return (Aerial.SkyModel)SkyModel; } }
        /// <summary>AirlightRgb as an array (linear, the frame's scale; set when AirlightSet).</summary>
        public double[] GetAirlight() { fixed (double* p = AirlightRgb) return Api.CopyOut(p, 3); }
        public EstimateFlags FlagSet { get { return (EstimateFlags)Flags; } }
        public bool IsPoorFit { get { return (Flags & (uint)EstimateFlags.PoorFit) != 0; } }

        /// <summary>One human-readable reason per poor-fit flag (high residual, few inliers, T at a
        /// bound, sun moved, no structure, T and the response not separable, T near a bound, the
        /// sky pointing to another sun), with the values and the thresholds of `options` (the options of the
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
                long fitted = SamplesUsed - CircumsolarExcluded;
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
            if ((Flags & (uint)EstimateFlags.NoStructure) != 0)
                w.Add("no structure: the sky has no usable structure (uniform, noise or too few distinct directions); T is not measured (sigma = inf)");
            if ((Flags & (uint)EstimateFlags.NotSeparable) != 0)
                w.Add(string.Format(inv, "T and the camera response cannot be told apart on this frame (response exponent {0:F3}, correlation with T {1:F2}): T = {2:F3} is not determined; give the camera's response (Response = ResponseMode.Held, ResponseExponent = p) or more of the sky",
                                    ResponseExponent, TurbidityResponseCorrelation, Turbidity));
            if ((Flags & (uint)EstimateFlags.NearBound) != 0)
            {
                var o = options;
                o.SkyModel = SkyModel;
                double lo, hi;
                o.EffectiveTurbidityBounds(out lo, out hi);
                w.Add(string.Format(inv, "T = {0:F3} lies within one sigma ({1:F3}) of a bound of the fitted range [{2}, {3}]: the sky does not decide T inside it",
                                    Turbidity, TurbiditySigma, lo, hi));
            }
            if ((Flags & (uint)EstimateFlags.SunMismatch) != 0)
                w.Add(string.Format(inv, "the sky points to another sun: a sun far from the one used fits with {0:F0} % of its residual (< SunMismatchCostRatio {1:F0} %); the sun's direction or the projection (Kind, NorthRad, FovRad, Mirrored) is likely wrong",
                                    100.0 * SunMismatchCostRatio, 100.0 * Native.SunMismatchCostRatio));
            if (IsPoorFit && w.Count == 0) w.Add(string.Format(inv, "poor fit (flags 0x{0:x})", Flags));
            return w;
        }

        public static EstimateResult Defaults()
        {
            Loader.EnsureLoaded();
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
        public long ProbeCount;
        public double SunChangeRad;          // re-estimate when the sun moved more
        public double MaxSkipS;              // re-estimate at least this often
        public double LutTolerance;
        public double LutMaxDistanceM;
        public double ObserverHeightM;       // atmosphere of the LUT test
        public int ScatteringModel;          // ScatteringModel
        public double ResetSigma;            // a measurement this many σ away restarts the filter
        // appended for the frame flow
        public double AirlightTimeConstantS; // τ (s) of the airlight filter; 0 = no smoothing
        public double AirlightOutlierRatio;  // > 1: a measured airlight beyond ×/÷ this in luminance is not fused
        // appended for camera profiles
        public IntPtr CameraProfile;         // const aerial_camera_profile*, copied at create; NULL: none

        public static TrackerOptions Defaults()
        {
            Loader.EnsureLoaded();
            var o = new TrackerOptions { StructSize = (uint)Marshal.SizeOf(typeof(TrackerOptions)) };
            Api.Check(Native.aerial_tracker_options_defaults(ref o), "aerial_tracker_options_defaults");
            return o;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct TrackerResult
    {
        public uint StructSize;
        public double Turbidity;             // filtered T (the estimates' attenuation T, = AttenuationTurbidity)
        public double TurbiditySigma;        // filtered 1σ
        public int Estimated;                // bool: this frame was estimated (0: skipped, or no usable sky)
        public int SkyChanged;               // bool: the probes changed (always 1 on the first frame)
        public int LutRebuilt;               // bool: LutTurbidity changed: refill the texture with it
        public double LutTurbidity;          // the T the LUT should hold
        public double AttenuationTurbidity;      // filtered attenuation T (the filter runs on it)
        public double AttenuationTurbiditySigma; // its filtered 1σ
        public int SkyModel;                 // SkyModel of the estimate the filter last took
        public int AirlightValid;            // bool: AirlightRgb holds a filtered airlight
        public fixed double AirlightRgb[3];  // filtered I∞: linear RGB, the frame's scale (0–1 for 8-bit)
        // appended after 1.0
        public int MeasurementHeld;          // bool: this frame's estimate jumped beyond ResetSigma and was held
        public int FilterRestarted;          // bool: a held jump was confirmed: the filter restarted here

        public bool IsEstimated { get { return Estimated != 0; } }
        public bool IsSkyChanged { get { return SkyChanged != 0; } }
        public bool IsLutRebuilt { get { return LutRebuilt != 0; } }
        public bool IsAirlightValid { get { return AirlightValid != 0; } }
        public bool IsMeasurementHeld { get { return MeasurementHeld != 0; } }
        public bool IsFilterRestarted { get { return FilterRestarted != 0; } }
        public Aerial.SkyModel Model { get { return (Aerial.SkyModel)SkyModel; } }
        /// <summary>The filtered airlight as an array (for RenderOptions.SetAirlight), or null
        /// until a frame's horizon band has been measured.</summary>
        public double[] GetAirlight()
        {
            if (AirlightValid == 0) return null;
            fixed (double* p = AirlightRgb) return Api.CopyOut(p, 3);
        }

        public static TrackerResult Defaults()
        {
            Loader.EnsureLoaded();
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
            Loader.EnsureLoaded();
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
        public long AirlightRingCount;
        public IntPtr ViewAzimuth;       // const aerial_image_view*
        public IntPtr Mask;              // const aerial_image_view*
        public double RemoveGammaFloor;
        public fixed double TargetAirlightRgb[3];
        public int RemoveFailBelowFloor; // bool

        public static RenderOptions Defaults()
        {
            Loader.EnsureLoaded();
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

        public double[] GetAirlight() { fixed (double* p = AirlightRgb) return Api.CopyOut(p, 3); }
        public double[] GetTargetAirlight() { fixed (double* p = TargetAirlightRgb) return Api.CopyOut(p, 3); }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct RenderReport
    {
        public uint StructSize;
        public long PixelsProcessed;
        public long PixelsSkipped;
        public double SkipDistanceM;
        public long PixelsBelowFloor;
        public long PixelsOverflowed; // float remove/transfer: results above float.MaxValue, written as it

        public static RenderReport Defaults()
        {
            Loader.EnsureLoaded();
            var r = new RenderReport { StructSize = (uint)Marshal.SizeOf(typeof(RenderReport)) };
            Api.Check(Native.aerial_render_report_defaults(ref r), "aerial_render_report_defaults");
            return r;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ImageSaveOptions
    {
        public uint StructSize;
        public int ExrCompression;       // ExrCompression. Default Zip
        public int PngLevel;             // zlib level [0, 9]. Default 1 (fast)
        public int JpegQuality;          // [1, 100]. Default 95
        public int ThreadCount;          // EXR and PNG encode threads; 0 = all cores. Default 0

        public static ImageSaveOptions Defaults()
        {
            Loader.EnsureLoaded();
            var o = new ImageSaveOptions { StructSize = (uint)Marshal.SizeOf(typeof(ImageSaveOptions)) };
            Api.Check(Native.aerial_image_save_options_defaults(ref o), "aerial_image_save_options_defaults");
            return o;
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
                case Status.Busy: return new AerialBusyException(function, message);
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

    /// <summary>AERIAL_ERROR_BUSY: a tracker or video was in use by another thread (or a context
    /// was being changed); nothing was done. The safe layer's Tracker and Video serialise their
    /// calls, so this comes from sharing a raw handle.</summary>
    public class AerialBusyException : AerialException
    {
        public AerialBusyException(string f, string m) : base(Status.Busy, f, m) { }
    }

    /// <summary>libaerial could not be loaded (or lacks a function, or is of another ABI): the
    /// message says which library name was looked up, where to put it and how to build it. A
    /// DllNotFoundException, so existing handlers still catch it; InnerException is the runtime's.</summary>
    public class AerialLibraryNotFoundException : DllNotFoundException
    {
        public string LibraryName { get; private set; }

        public AerialLibraryNotFoundException(string libraryName, string message, Exception inner)
            : base(message, inner)
        {
            LibraryName = libraryName;
        }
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

    /// <summary>Owns an aerial_camera_profile*; released with aerial_camera_profile_destroy.</summary>
    public sealed class CameraProfileHandle : SafeHandle
    {
        public CameraProfileHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        protected override bool ReleaseHandle()
        {
            return Native.aerial_camera_profile_destroy(handle) == Status.Ok;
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

    /// <summary>Owns an aerial_video*; released with aerial_video_destroy.</summary>
    public sealed class VideoHandle : SafeHandle
    {
        public VideoHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        protected override bool ReleaseHandle()
        {
            return Native.aerial_video_destroy(handle) == Status.Ok;
        }
    }

    /// <summary>Owns an aerial_image* (pixels the library allocated); released with
    /// aerial_image_destroy.</summary>
    public sealed class ImageHandle : SafeHandle
    {
        public ImageHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }
        protected override bool ReleaseHandle()
        {
            return Native.aerial_image_destroy(handle) == Status.Ok;
        }

        /// <summary>A view of the image's pixels (aerial_image_borrow), valid while this handle
        /// is open.</summary>
        public ImageView Borrow()
        {
            ImageView v;
            Api.Check(Native.aerial_image_borrow(this, out v), "aerial_image_borrow");
            return v;
        }
    }

    // ------------------------------------------------------------------------------------------
    // P/Invoke declarations: every function of aerial.h
    // ------------------------------------------------------------------------------------------
    public static class Native
    {
        /// <summary>The name DllImport looks up. iOS and WebGL link libaerial statically into the
        /// player ("__Internal": libaerial.a / the emscripten build); everywhere else it is loaded
        /// at run time: libaerial.so (Linux, Android), libaerial.dylib or aerial.bundle (macOS),
        /// aerial.dll (Windows).</summary>
#if (UNITY_IOS || UNITY_WEBGL) && !UNITY_EDITOR
        public const string Library = "__Internal";
#else
        public const string Library = "aerial";
#endif
        public const uint ExpectedAbiVersion = 1;
        public const double LutTurbidityEpsilon = 0.25;   // AERIAL_LUT_TURBIDITY_EPSILON
        public const double SkyTurbidityMin = 1.7;        // AERIAL_SKY_TURBIDITY_MIN
        public const double SkyTurbidityMax = 25.0;       // AERIAL_SKY_TURBIDITY_MAX
        public const double HosekTurbidityMin = 1.0;      // AERIAL_HOSEK_TURBIDITY_MIN
        public const double HosekTurbidityMax = 10.0;     // AERIAL_HOSEK_TURBIDITY_MAX
        public const double DefaultGroundAlbedo = 0.2;    // AERIAL_DEFAULT_GROUND_ALBEDO
        public const double ResponseSeparableCorrelation = 0.9; // AERIAL_RESPONSE_SEPARABLE_CORRELATION: |corr(T, p)| above it: NotSeparable
        public const double SunMismatchCostRatio = 0.5;   // AERIAL_SUN_MISMATCH_COST_RATIO: a far sun below it: SunMismatch
        const CallingConvention CC = CallingConvention.Cdecl;

        // status, errors, version
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_status_name(int status);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_status_from_name(byte[] name, out int status);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_last_error();
        [DllImport(Library, CallingConvention = CC)] public static extern uint aerial_abi_version();
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_version_string();
        [DllImport(Library, CallingConvention = CC)] public static extern uint aerial_version_number();

        // atmosphere
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_scattering_model_from_name(byte[] name, out int model);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_scattering_model_name(int model);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_atmosphere_defaults(ref Atmosphere atmosphere);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_atmosphere_scattering_coefficients(ref Atmosphere atmosphere, double wavelengthNm, out double betaRayleighPerM, out double betaMiePerM);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_visibility_from_turbidity(ref Atmosphere atmosphere, out double visibilityM);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_turbidity_from_visibility(ref Atmosphere atmosphere, double visibilityM, out double turbidity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_atmosphere_weather_class(ref Atmosphere atmosphere, out int weatherClass);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_weather_class_name(int weatherClass);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_weather_class_from_name(byte[] name, out int weatherClass);

        // sky model
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_luminance_ratio(double turbidity, Direction sun, Direction view, Direction reference, out double ratio);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_xyY(double turbidity, Direction sun, Direction view, [Out] double[] xyY);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_zenith_xyY(double turbidity, double sunZenithRad, [Out] double[] xyY);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_sky_model_name(int skyModel);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_model_from_name(byte[] name, out int skyModel);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_hosek_wilkie_xyz(double turbidity, double groundAlbedo, double sunElevationRad, double viewZenithRad, double gammaRad, [Out] double[] xyz);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_attenuation_turbidity_from_hosek_wilkie(double turbidity, double groundAlbedo, double sunZenithRad, out double attenuationTurbidity);

        // context and cameras
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_options_defaults(ref ContextOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_create(ref ContextOptions options, out ContextHandle context);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_context_create")] public static extern Status aerial_context_create_default(IntPtr nullOptions, out ContextHandle context);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_destroy(IntPtr context);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_set_camera(ContextHandle context, byte[] name);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_set_camera_sensitivity(ContextHandle context, double[] wavelengthNm, double[] rgb, long count, byte[] label);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_load_camera_csv(ContextHandle context, byte[] path);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_camera_name(ContextHandle context, [Out] byte[] buffer, int capacity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_count(out long count);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_describe(long index, ref CameraInfoNative info);

        // attenuation and LUTs
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_attenuation_compute(ContextHandle context, ref Atmosphere atmosphere, double elevationRad, double[] distanceM, long count, [Out] double[] gammaRgb);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_attenuation_compute")] public static extern Status aerial_attenuation_ptr(IntPtr context, IntPtr atmosphere, double elevationRad, IntPtr distanceM, long count, IntPtr gammaRgb);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_attenuation_compute_reference(ContextHandle context, ref Atmosphere atmosphere, double elevationRad, double[] distanceM, long count, [Out] double[] gammaRgb);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_layout_from_name(byte[] name, out int layout);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_lut_layout_name(int layout);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_texel_format_name(int texelFormat);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_texel_format_from_name(byte[] name, out int texelFormat);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_lut_row_order_name(int rowOrder);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_row_order_from_name(byte[] name, out int rowOrder);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_desc_defaults(ref LutDesc desc);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_size_bytes(ref LutDesc desc, out ulong sizeBytes);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_fill(ContextHandle context, ref Atmosphere atmosphere, ref LutDesc desc, IntPtr texels, ulong capacityBytes);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_texel_to_params(ref LutDesc desc, double x, double y, out double distanceM, out double rowParameter);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_params_to_uv(ref LutDesc desc, double distanceM, double rowParameter, out double uTex, out double vTex);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_lut_write_exr(ref LutDesc desc, IntPtr texels, byte[] path);

        // images
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_pixel_format_name(int format);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_pixel_format_from_name(byte[] name, out int format);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_transfer_function_name(int transfer);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_transfer_function_from_name(byte[] name, out int transfer);
        [DllImport(Library, CallingConvention = CC)] public static extern int aerial_pixel_format_bytes(int format);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_create(int width, int height, int format, int transfer, out ImageHandle image);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_load(ContextHandle context, byte[] path, out ImageHandle image);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_image_load")] public static extern Status aerial_image_load_default(IntPtr nullContext, byte[] path, out ImageHandle image);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_borrow(ImageHandle image, out ImageView view);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_destroy(IntPtr image);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_exr_compression_name(int compression);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_exr_compression_from_name(byte[] name, out int compression);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_save_options_defaults(ref ImageSaveOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_image_save(byte[] path, ref ImageView image, ref ImageSaveOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_context_max_image_pixels(ContextHandle context, out long maxImagePixels);

        // camera capture (libcamera)
        [DllImport(Library, CallingConvention = CC)] public static extern int aerial_capture_available();
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_capture_camera_count(out long count);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_capture_camera_id(long index, [Out] byte[] buffer, int capacity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_capture_frame(long index, int timeoutMs, out ImageHandle image);

        // projections
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_kind_from_name(byte[] name, out int kind);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_projection_kind_name(int kind);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_defaults(ref Projection projection);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_response_kind_name(int responseKind);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_response_kind_from_name(byte[] name, out int responseKind);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_load(IntPtr context, byte[] path, out CameraProfileHandle profile);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_from_json(byte[] text, long length, out CameraProfileHandle profile);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_destroy(IntPtr profile);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_describe(CameraProfileHandle profile, ref CameraProfileInfo info);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_name(CameraProfileHandle profile, [Out] byte[] buffer, int capacity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_sensitivity(CameraProfileHandle profile, [Out] byte[] buffer, int capacity);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_projection(CameraProfileHandle profile, ref Projection projection);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_camera_profile_linear_rgb(CameraProfileHandle profile, ref ImageView frame, long x, long y, [Out] double[] rgb, out int clipped);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_load_calibration(ref Projection projection, byte[] path);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_pixel_to_direction(ref Projection projection, double x, double y, out Direction direction, out int valid);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_direction_to_pixel(ref Projection projection, Direction direction, out double x, out double y, out int valid);

        // sun
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_query_defaults(ref SunQuery query);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_position_compute(ref SunQuery query, ref SunPosition position);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_position_defaults(ref SunPosition position);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_airlight_ring_estimate(ref ImageView sky, ref Projection projection, double bandRad, double percentile, long ringCount, [Out] float[] ringRgb);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_utc_parse(byte[] text, out double unixTimeS);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_fit_options_defaults(ref SunFitOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_fit_result_defaults(ref SunFitResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_projection_fit_to_sun(SunFix[] fixes, long count, ref SunFitOptions options, ref Projection projection, ref SunFitResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sun_detect(ref ImageView sky, ref Projection projection, out Direction sun, out double confidence);

        // estimation
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_robust_mode_name(int robustMode);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_robust_mode_from_name(byte[] name, out int robustMode);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_termination_name(int termination);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_termination_from_name(byte[] name, out int termination);
        [DllImport(Library, CallingConvention = CC)] public static extern IntPtr aerial_response_mode_name(int responseMode);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_response_mode_from_name(byte[] name, out int responseMode);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_estimate_options_defaults(ref EstimateOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_estimate_result_defaults(ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_turbidity_estimate(ref ImageView sky, ref Projection projection, Direction sun, ref EstimateOptions options, ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_turbidity_estimate")] public static extern Status aerial_turbidity_estimate_profile_geometry(ref ImageView sky, IntPtr nullProjection, Direction sun, ref EstimateOptions options, ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_turbidity_estimate_samples(Direction[] directions, double[] luminance, long count, Direction sun, ref EstimateOptions options, ref EstimateResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_mask_options_defaults(ref SkyMaskOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_mask_compute([In] ImageView[] frames, long frameCount, ref Projection projection, ref SkyMaskOptions options, ref ImageView mask);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_airlight_estimate(ref ImageView sky, ref Projection projection, double bandRad, double percentile, [Out] double[] airlightRgb);

        // video: the turbidity tracker and frame sources
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_options_defaults(ref TrackerOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_create(ContextHandle context, ref TrackerOptions options, out TrackerHandle tracker);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_tracker_create")] public static extern Status aerial_tracker_create_default(ContextHandle context, IntPtr nullOptions, out TrackerHandle tracker);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_destroy(IntPtr tracker);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_result_defaults(ref TrackerResult result);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_update(TrackerHandle tracker, ref ImageView frame, ref Projection projection, Direction sun, double timeS, ref EstimateOptions options, ref TrackerResult result, ref EstimateResult estimate);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_tracker_update")] public static extern Status aerial_tracker_update_profile_geometry(TrackerHandle tracker, ref ImageView frame, IntPtr nullProjection, Direction sun, double timeS, ref EstimateOptions options, ref TrackerResult result, ref EstimateResult estimate);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_tracker_atmosphere(TrackerHandle tracker, ref Atmosphere atmosphere);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_open(ContextHandle context, byte[] source, out VideoHandle video);
        [DllImport(Library, CallingConvention = CC, EntryPoint = "aerial_video_open")] public static extern Status aerial_video_open_default(IntPtr nullContext, byte[] source, out VideoHandle video);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_destroy(IntPtr video);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_fps(VideoHandle video, out double fps);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_video_read(VideoHandle video, out ImageHandle image, out int hasFrame);

        // sky synthesis
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_render_desc_defaults(ref SkyRenderDesc desc);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_sky_render(ref SkyRenderDesc desc, ref ImageView image, out double luminanceMax);

        // CPU rendering
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_options_defaults(ref RenderOptions options);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_report_defaults(ref RenderReport report);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_apply(ContextHandle context, ref Atmosphere atmosphere, ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions options, ref RenderReport report);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_remove(ContextHandle context, ref Atmosphere atmosphere, ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions options, ref RenderReport report);
        [DllImport(Library, CallingConvention = CC)] public static extern Status aerial_render_transfer(ContextHandle context, ref Atmosphere from, ref Atmosphere to, ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions options, ref RenderReport report);
    }

}
