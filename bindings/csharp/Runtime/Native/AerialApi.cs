// AerialApi.cs — the safe layer over Aerial.Native (AerialNative.cs): exceptions carrying
// aerial_last_error(), SafeHandles, managed arrays instead of pointers, strings marshalled as UTF-8
// with the terminator added here, and a clear AerialLibraryNotFoundException when libaerial is
// missing (Loader.EnsureLoaded, run at first use). Callers need no `unsafe`.
using System;
using System.Collections.Generic;
using System.IO;
using System.Runtime.InteropServices;
using System.Text;

namespace Aerial
{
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

        // A string argument as a NUL-terminated UTF-8 C string. A NUL inside would end the C string
        // there (a path naming another file: "a.png\0junk" loading a.png): ArgumentException naming
        // the parameter.
        public static byte[] Utf8(string s, string paramName)
        {
            if (s == null) return null;
            int nul = s.IndexOf('\0');
            if (nul >= 0)
                throw new ArgumentException(string.Format(System.Globalization.CultureInfo.InvariantCulture,
                    "{0} contains a NUL character at index {1} (a C string would end there)", paramName, nul),
                    paramName);
            var b = Encoding.UTF8.GetBytes(s);
            var z = new byte[b.Length + 1];
            Array.Copy(b, z, b.Length);
            return z;
        }

        internal static unsafe double[] CopyOut(double* p, int n)
        {
            var a = new double[n];
            for (int i = 0; i < n; ++i) a[i] = p[i];
            return a;
        }

        internal static unsafe void CopyIn(double[] a, double* p, int n, string name)
        {
            if (a == null) throw new ArgumentNullException(name);
            if (a.Length != n) throw new ArgumentException(name + " must hold " + n + " values", name);
            for (int i = 0; i < n; ++i) p[i] = a[i];
        }

        internal static unsafe string Utf8Fixed(byte* p, int capacity)
        {
            int n = 0;
            while (n < capacity && p[n] != 0) ++n;
            var bytes = new byte[n];
            for (int i = 0; i < n; ++i) bytes[i] = p[i];
            return Encoding.UTF8.GetString(bytes);
        }

        public static string LastError() { Loader.EnsureLoaded(); return Utf8(Native.aerial_last_error()); }
        /// <summary>"AERIAL_ERROR_INVALID_ARGUMENT", …; null for an unknown value.</summary>
        public static string StatusName(Status s) { Loader.EnsureLoaded(); return Utf8(Native.aerial_status_name((int)s)); }
        public static string VersionString { get { Loader.EnsureLoaded(); return Utf8(Native.aerial_version_string()); } }
        /// <summary>MAJOR·10000 + MINOR·100 + PATCH of the loaded library (10000 for 1.0.0).</summary>
        public static uint VersionNumber { get { Loader.EnsureLoaded(); return Native.aerial_version_number(); } }
        public static uint AbiVersion { get { Loader.EnsureLoaded(); return Native.aerial_abi_version(); } }

        /// <summary>Throws the status's exception (with aerial_last_error()) unless Ok.</summary>
        public static void Check(Status status, string function)
        {
            if (status != Status.Ok) throw AerialException.Create(status, function, LastError());
        }

        public static void ScatteringCoefficients(Atmosphere atmosphere, double wavelengthNm,
                                                  out double betaRayleighPerM, out double betaMiePerM)
        {
            Check(Native.aerial_atmosphere_scattering_coefficients(ref atmosphere, wavelengthNm, out betaRayleighPerM,
                                                        out betaMiePerM), "aerial_atmosphere_scattering_coefficients");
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
        public static string SkyModelName(SkyModel model) { Loader.EnsureLoaded(); return Utf8(Native.aerial_sky_model_name((int)model)); }

        /// <summary>Hosek–Wilkie 2012 F·L_M of X, Y, Z (Y·683 is cd/m²) at view zenith θ and angle γ
        /// to the sun, for a sun elevation η (docs/equations.md §6). AerialOutOfDomainException outside the domain.</summary>
        public static double[] HosekWilkieXyz(double turbidity, double groundAlbedo, double sunElevationRad,
                                              double viewZenithRad, double gammaRad)
        {
            Loader.EnsureLoaded();
            var xyz = new double[3];
            Check(Native.aerial_sky_hosek_wilkie_xyz(turbidity, groundAlbedo, sunElevationRad, viewZenithRad, gammaRad, xyz),
                  "aerial_sky_hosek_wilkie_xyz");
            return xyz;
        }

        /// <summary>The Preetham T of a Hosek–Wilkie sky (an estimate's AttenuationTurbidity).</summary>
        public static double AttenuationTurbidityOfHosekWilkie(double turbidity, double groundAlbedo, double sunZenithRad)
        {
            Loader.EnsureLoaded();
            double t;
            Check(Native.aerial_attenuation_turbidity_from_hosek_wilkie(turbidity, groundAlbedo, sunZenithRad, out t),
                  "aerial_attenuation_turbidity_from_hosek_wilkie");
            return t;
        }

        /// <summary>Great-circle angle (rad) between two directions.</summary>
        public static double AngleBetween(Direction a, Direction b)
        {
            double c = Math.Sin(a.ZenithRad) * Math.Sin(b.ZenithRad) * Math.Cos(a.AzimuthRad - b.AzimuthRad)
                     + Math.Cos(a.ZenithRad) * Math.Cos(b.ZenithRad);
            return Math.Acos(Math.Max(-1.0, Math.Min(1.0, c)));
        }

        /// <summary>Estimate T from a sky frame (aerial_turbidity_estimate). The projection's size
        /// must match the frame. Throws on failure (Status.NotConverged: the fit gave up).</summary>
        /// <summary>Estimate T through a camera profile: its geometry is the projection and the
        /// sampled pixels are linearised through it (aerial_turbidity_estimate with
        /// options.camera_profile and a NULL projection).</summary>
        public static Estimate EstimateTurbidity(ImageView sky, Direction sun, CameraProfile profile, EstimateOptions options)
        {
            if (profile == null) throw new ArgumentNullException("profile");
            var r = EstimateResult.Defaults();
            options.CameraProfile = profile.Pointer;
            Check(Native.aerial_turbidity_estimate_profile_geometry(ref sky, IntPtr.Zero, sun, ref options, ref r), "aerial_turbidity_estimate");
            GC.KeepAlive(profile);
            return new Estimate(r, options, sun);
        }

        public static Estimate EstimateTurbidity(ImageView sky, Projection projection, Direction sun, EstimateOptions options)
        {
            var r = EstimateResult.Defaults();
            Check(Native.aerial_turbidity_estimate(ref sky, ref projection, sun, ref options, ref r), "aerial_turbidity_estimate");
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
            Check(Native.aerial_turbidity_estimate_samples(directions, luminance, directions.Length, sun, ref options, ref r),
                  "aerial_turbidity_estimate_samples");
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
            Loader.EnsureLoaded();
            long n;
            Check(Native.aerial_camera_count(out n), "aerial_camera_count");
            var list = new CameraInfo[n];
            for (long i = 0; i < n; ++i)
            {
                var info = new CameraInfoNative { StructSize = (uint)Marshal.SizeOf(typeof(CameraInfoNative)) };
                Check(Native.aerial_camera_describe(i, ref info), "aerial_camera_describe");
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
        /// <summary>p of value ∝ luminance^p: fitted when IsResponseFitted, else as held.</summary>
        public double ResponseExponent { get { return Result.ResponseExponent; } }
        public double ResponseExponentSigma { get { return Result.ResponseExponentSigma; } }   // 0 when held
        public double TurbidityResponseCorrelation { get { return Result.TurbidityResponseCorrelation; } } // 0 when held
        public bool IsResponseFitted { get { return Result.IsResponseFitted; } }
        public double TurbiditySigmaFit { get { return Result.TurbiditySigmaFit; } }           // σ_T from the curvature
        public double TurbiditySigmaSky { get { return Result.TurbiditySigmaSky; } }           // σ_T from the sector jackknife (NaN: not run)
        public double SunMismatchCostRatio { get { return Result.SunMismatchCostRatio; } }     // < Native.SunMismatchCostRatio: SunMismatch
        public long SamplesUsed { get { return Result.SamplesUsed; } }
        public long Inliers { get { return Result.Inliers; } }
        public long CircumsolarExcluded { get { return Result.CircumsolarExcluded; } }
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
            Loader.EnsureLoaded();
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
            Api.Check(Native.aerial_context_set_camera(Handle, Api.Utf8(name, "name")), "aerial_context_set_camera");
        }

        public void LoadCameraCsv(string path)
        {
            Api.Check(Native.aerial_context_load_camera_csv(Handle, Api.Utf8(path, "path")), "aerial_context_load_camera_csv");
        }

        /// <summary>rgb: count×3 interleaved r,g,b.</summary>
        public void SetCameraSensitivity(double[] wavelengthNm, double[] rgb, string label = null)
        {
            if (wavelengthNm == null) throw new ArgumentNullException("wavelengthNm");
            if (rgb == null || rgb.Length != 3 * wavelengthNm.Length)
                throw new ArgumentException("rgb must hold 3 values per wavelength", "rgb");
            Api.Check(Native.aerial_context_set_camera_sensitivity(Handle, wavelengthNm, rgb, wavelengthNm.Length,
                                                                   Api.Utf8(label, "label")),
                      "aerial_context_set_camera_sensitivity");
        }

        /// <summary>Pixel limit of the images loaded through this context (the default resolved).</summary>
        public long MaxImagePixels
        {
            get
            {
                long n;
                Api.Check(Native.aerial_context_max_image_pixels(Handle, out n), "aerial_context_max_image_pixels");
                return n;
            }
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
            Api.Check(Native.aerial_attenuation_compute(Handle, ref atmosphere, elevationRad, distancesM, distancesM.Length, g),
                      "aerial_attenuation_compute");
            return g;
        }

        public double[] AttenuationReference(Atmosphere atmosphere, double[] distancesM, double elevationRad = 0.0)
        {
            if (distancesM == null) throw new ArgumentNullException("distancesM");
            var g = new double[3 * distancesM.Length];
            Api.Check(Native.aerial_attenuation_compute_reference(Handle, ref atmosphere, elevationRad, distancesM,
                                                          distancesM.Length, g), "aerial_attenuation_compute_reference");
            return g;
        }

        /// <summary>Eq. 16 (Render.Apply on this context).</summary>
        public Image Apply(Atmosphere atmosphere, Image src, Image depth, RenderOptions? options = null)
        {
            return Render.Apply(this, atmosphere, src, depth, options);
        }

        /// <summary>Inverse Eq. 16 (Render.Remove on this context).</summary>
        public Image Remove(Atmosphere atmosphere, Image src, Image depth, RenderOptions? options = null)
        {
            return Render.Remove(this, atmosphere, src, depth, options);
        }

        /// <summary>Eq. 18 (Render.Transfer on this context).</summary>
        public Image Transfer(Atmosphere from, Atmosphere to, Image src, Image depth, RenderOptions? options = null)
        {
            return Render.Transfer(this, from, to, src, depth, options);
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

    /// <summary>One Tracker.Update: the tracker's result, this frame's estimate and the atmosphere
    /// to render through (aerial_tracker_update, aerial_tracker_atmosphere).</summary>
    public sealed class TrackerUpdate
    {
        public TrackerResult Result { get; private set; }
        /// <summary>This frame's estimate when IsEstimated (else its defaults, termination Failure).</summary>
        public EstimateResult Estimate { get; private set; }
        /// <summary>Pass as is to LUT fill (when IsLutRebuilt) and apply: the filtered T, the
        /// tracker options' height and scattering model.</summary>
        public Atmosphere Atmosphere { get; private set; }

        public TrackerUpdate(TrackerResult result, EstimateResult estimate, Atmosphere atmosphere)
        {
            Result = result;
            Estimate = estimate;
            Atmosphere = atmosphere;
        }

        public double Turbidity { get { return Result.Turbidity; } }
        public double TurbiditySigma { get { return Result.TurbiditySigma; } }
        public double AttenuationTurbidity { get { return Result.AttenuationTurbidity; } }
        public double AttenuationTurbiditySigma { get { return Result.AttenuationTurbiditySigma; } }
        public double LutTurbidity { get { return Result.LutTurbidity; } }
        public bool IsEstimated { get { return Result.IsEstimated; } }
        public bool IsSkyChanged { get { return Result.IsSkyChanged; } }
        public bool IsLutRebuilt { get { return Result.IsLutRebuilt; } }
        public bool IsAirlightValid { get { return Result.IsAirlightValid; } }
        /// <summary>This frame's estimate jumped beyond ResetSigma: held, not fused, until a
        /// second frame agrees.</summary>
        public bool IsMeasurementHeld { get { return Result.IsMeasurementHeld; } }
        /// <summary>A held jump was confirmed by this frame: the filter restarted at it.</summary>
        public bool IsFilterRestarted { get { return Result.IsFilterRestarted; } }
        public SkyModel Model { get { return Result.Model; } }
        /// <summary>The filtered airlight (for RenderOptions.SetAirlight), or null until measured.</summary>
        public double[] GetAirlight() { return Result.GetAirlight(); }
    }

    /// <summary>Tracks T over a video (aerial_tracker): a scalar Kalman filter over per-frame
    /// estimates that skips frames whose probes and sun did not change and says when the
    /// attenuation LUT must be refilled (TrackerUpdate.IsLutRebuilt, LutTurbidity). The native
    /// tracker takes one call at a time (AERIAL_ERROR_BUSY otherwise): Update and Dispose are
    /// serialised with a lock.</summary>
    /// <summary>A camera profile (docs/camera_profile.md): the camera's inverse response,
    /// black and saturation levels, vignetting, geometry and exposure, read from a versioned JSON
    /// file. Estimation linearises the pixels it samples through it (Api.EstimateTurbidity with a
    /// profile; Tracker with one). Immutable: one profile may be used from several threads.</summary>
    public sealed class CameraProfile : IDisposable
    {
        readonly CameraProfileHandle handle;

        CameraProfile(CameraProfileHandle h) { handle = h; }

        /// <summary>Read a profile file; throws naming the file and the key when it is malformed.</summary>
        public static CameraProfile Load(string path)
        {
            Loader.EnsureLoaded();
            CameraProfileHandle h;
            Api.Check(Native.aerial_camera_profile_load(IntPtr.Zero, Api.Utf8(path, "path"), out h), "aerial_camera_profile_load");
            return new CameraProfile(h);
        }

        /// <summary>A profile from JSON text.</summary>
        public static CameraProfile FromJson(string text)
        {
            Loader.EnsureLoaded();
            if (text == null) throw new ArgumentNullException("text");
            var bytes = Encoding.UTF8.GetBytes(text);
            CameraProfileHandle h;
            Api.Check(Native.aerial_camera_profile_from_json(bytes, bytes.Length, out h), "aerial_camera_profile_from_json");
            return new CameraProfile(h);
        }

        public CameraProfileHandle Handle
        {
            get
            {
                if (handle == null || handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Aerial.CameraProfile");
                return handle;
            }
        }

        /// <summary>The pointer for EstimateOptions.CameraProfile / TrackerOptions.CameraProfile;
        /// valid while this profile is not disposed.</summary>
        public IntPtr Pointer { get { return Handle.DangerousGetHandle(); } }

        public void Dispose() { if (handle != null) handle.Dispose(); }

        public CameraProfileInfo Info
        {
            get
            {
                var info = new CameraProfileInfo { StructSize = (uint)Marshal.SizeOf(typeof(CameraProfileInfo)) };
                Api.Check(Native.aerial_camera_profile_describe(Handle, ref info), "aerial_camera_profile_describe");
                return info;
            }
        }

        string Text(Func<CameraProfileHandle, byte[], int, Status> f, string function)
        {
            var buf = new byte[4096];
            Api.Check(f(Handle, buf, buf.Length), function);
            int n = Array.IndexOf(buf, (byte)0);
            return Encoding.UTF8.GetString(buf, 0, n < 0 ? buf.Length : n);
        }

        /// <summary>The file's "name" ("" when none).</summary>
        public string Name { get { return Text(Native.aerial_camera_profile_name, "aerial_camera_profile_name"); } }
        /// <summary>The built-in sensitivity name ("" when none), for Context.SetCamera.</summary>
        public string Sensitivity { get { return Text(Native.aerial_camera_profile_sensitivity, "aerial_camera_profile_sensitivity"); } }

        /// <summary>The geometry; throws (Status.NoData) when the profile has none.</summary>
        public Projection GetProjection()
        {
            var p = Projection.Defaults();
            Api.Check(Native.aerial_camera_profile_projection(Handle, ref p), "aerial_camera_profile_projection");
            return p;
        }

        /// <summary>A channel's tabulated inverse response (a copy), or null unless Table.</summary>
        public double[] GetResponseTable(int channel)
        {
            var info = Info;
            IntPtr p = info.ResponseTablePointer(channel);
            if (p == IntPtr.Zero) return null;
            var a = new double[info.ResponseTableCount];
            Marshal.Copy(p, a, 0, a.Length);
            GC.KeepAlive(this);
            return a;
        }

        /// <summary>Pixel (x, y) linearised as estimation does; clipped: a channel at or above the
        /// saturation level.</summary>
        public double[] LinearRgb(ImageView frame, long x, long y, out bool clipped)
        {
            var rgb = new double[3];
            int c;
            Api.Check(Native.aerial_camera_profile_linear_rgb(Handle, ref frame, x, y, rgb, out c), "aerial_camera_profile_linear_rgb");
            clipped = c != 0;
            return rgb;
        }
    }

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

        /// <summary>A tracker whose frames are linearised through a camera profile (copied: the
        /// profile may be disposed afterwards); UpdateWithProfileGeometry takes its geometry.</summary>
        public Tracker(Context context, TrackerOptions options, CameraProfile profile)
        {
            if (context == null) throw new ArgumentNullException("context");
            if (profile == null) throw new ArgumentNullException("profile");
            options.CameraProfile = profile.Pointer;
            Api.Check(Native.aerial_tracker_create(context.Handle, ref options, out handle), "aerial_tracker_create");
            GC.KeepAlive(profile);
        }

        public TrackerHandle Handle
        {
            get
            {
                if (handle == null || handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Aerial.Tracker");
                return handle;
            }
        }

        public void Dispose()
        {
            lock (gate)  // after an Update running on another thread
            {
                if (handle != null) handle.Dispose();
            }
        }

        /// <summary>The atmosphere to render through (aerial_tracker_atmosphere); throws
        /// AerialException (Status.NoData) before the first estimate.</summary>
        public Atmosphere Atmosphere
        {
            get
            {
                var a = Atmosphere.Defaults();
                lock (gate)
                    Api.Check(Native.aerial_tracker_atmosphere(Handle, ref a), "aerial_tracker_atmosphere");
                return a;
            }
        }

        /// <summary>Feed one frame taken at timeS (seconds, non-decreasing). The projection's size
        /// must match the frame. Throws AerialException (Status.NoData) until a first frame with
        /// a usable sky; AerialInvalidArgumentException when timeS decreases.</summary>
        public TrackerUpdate Update(ImageView frame, Projection projection, Direction sun, double timeS,
                                    EstimateOptions options)
        {
            var r = TrackerResult.Defaults();
            var e = EstimateResult.Defaults();
            var a = Atmosphere.Defaults();
            lock (gate)
            {
                Api.Check(Native.aerial_tracker_update(Handle, ref frame, ref projection, sun, timeS, ref options, ref r,
                                                       ref e),
                          "aerial_tracker_update");
                Api.Check(Native.aerial_tracker_atmosphere(Handle, ref a), "aerial_tracker_atmosphere");
            }
            return new TrackerUpdate(r, e, a);
        }

        /// <summary>A frame whose projection is the tracker's camera profile's geometry (the tracker
        /// was created with a profile that has one; aerial_tracker_update with a NULL projection).</summary>
        public TrackerUpdate UpdateWithProfileGeometry(ImageView frame, Direction sun, double timeS, EstimateOptions options)
        {
            var r = TrackerResult.Defaults();
            var e = EstimateResult.Defaults();
            var a = Atmosphere.Defaults();
            lock (gate)
            {
                Api.Check(Native.aerial_tracker_update_profile_geometry(Handle, ref frame, IntPtr.Zero, sun, timeS, ref options,
                                                                        ref r, ref e),
                          "aerial_tracker_update");
                Api.Check(Native.aerial_tracker_atmosphere(Handle, ref a), "aerial_tracker_atmosphere");
            }
            return new TrackerUpdate(r, e, a);
        }

        public TrackerUpdate Update(ImageView frame, Projection projection, Direction sun, double timeS)
        {
            return Update(frame, projection, sun, timeS, EstimateOptions.Defaults());
        }

        /// <summary>A managed frame (any format the estimator takes: 8-bit sRGB or linear float);
        /// projection: null = the default fisheye-equidistant of the frame's size.</summary>
        public TrackerUpdate Update(Image frame, Direction sun, double timeS, EstimateOptions? options = null,
                                    Projection? projection = null)
        {
            if (frame == null) throw new ArgumentNullException("frame");
            var p = projection ?? Projection.Create(frame.Width, frame.Height);
            using (var pin = frame.Pin())
                return Update(pin.View, p, sun, timeS, options ?? EstimateOptions.Defaults());
        }

        /// <summary>A linear RGB32F frame (width×height×3 floats, row-major) seen through the
        /// default fisheye-equidistant projection of its size.</summary>
        public TrackerUpdate Update(float[] rgb, int width, int height, Direction sun, double timeS)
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

        /// <summary>The frame as an Image (8-bit formats share Pixels; float formats are copied).</summary>
        public Image ToImage()
        {
            if (!Image.IsFloat(Format)) return new Image(Pixels, Width, Height, Format, Transfer);
            var f = new float[Pixels.Length / 4];
            Buffer.BlockCopy(Pixels, 0, f, 0, Pixels.Length);
            return new Image(f, Width, Height, Format);
        }
    }

    /// <summary>Frames from a video file (OpenCV videoio) or an image sequence given as a glob
    /// pattern with *, ? or [...] (expanded and sorted). A source that names an existing file is
    /// that file ("clip[1].avi" is never clip1.avi).</summary>
    public sealed class Video : IDisposable
    {
        readonly VideoHandle handle;
        readonly object gate = new object();  // one call at a time on the native video

        /// <summary>Image-sequence frames bounded by the default pixel limit.</summary>
        public Video(string source)
        {
            if (source == null) throw new ArgumentNullException("source");
            Loader.EnsureLoaded();
            Api.Check(Native.aerial_video_open_default(IntPtr.Zero, Api.Utf8(source, "source"), out handle), "aerial_video_open");
        }

        /// <summary>Image-sequence frames bounded by the context's MaxImagePixels (the limit is
        /// copied: the context may be disposed first).</summary>
        public Video(string source, Context context)
        {
            if (source == null) throw new ArgumentNullException("source");
            if (context == null) throw new ArgumentNullException("context");
            Api.Check(Native.aerial_video_open(context.Handle, Api.Utf8(source, "source"), out handle), "aerial_video_open");
        }

        public VideoHandle Handle
        {
            get
            {
                if (handle == null || handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Aerial.Video");
                return handle;
            }
        }

        public void Dispose()
        {
            lock (gate)
            {
                if (handle != null) handle.Dispose();
            }
        }

        /// <summary>Frames per second of a video file, 0 when unknown (image sequences).</summary>
        public double Fps
        {
            get
            {
                double fps;
                lock (gate)
                    Api.Check(Native.aerial_video_fps(Handle, out fps), "aerial_video_fps");
                return fps;
            }
        }

        /// <summary>The next frame (a managed copy), or false at the end.</summary>
        public bool Read(out VideoFrame frame)
        {
            frame = null;
            ImageHandle image;
            int has;
            lock (gate)
                Api.Check(Native.aerial_video_read(Handle, out image, out has), "aerial_video_read");
            using (image)
            {
                if (has == 0) return false;
                var v = image.Borrow();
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
            return true;
        }
    }

    // ------------------------------------------------------------------------------------------
    // Loading libaerial: a clear message when it is missing
    // ------------------------------------------------------------------------------------------
    /// <summary>Loads libaerial at first use (every safe-layer entry point calls EnsureLoaded) and
    /// turns the runtime's DllNotFoundException / EntryPointNotFoundException / BadImageFormatException
    /// into an AerialLibraryNotFoundException that says which library name was looked up, where it
    /// goes and how to build it. Code calling Aerial.Native directly gets the runtime's exception.</summary>
    public static class Loader
    {
        static volatile bool loaded;
        static readonly object gate = new object();

        public static void EnsureLoaded()
        {
            if (loaded) return;
            lock (gate)
            {
                if (loaded) return;
                uint abi;
                try { abi = Native.aerial_abi_version(); }
                catch (DllNotFoundException e) { throw Missing(Native.Library, e); }
                catch (EntryPointNotFoundException e) { throw Missing(Native.Library, e); }
                catch (BadImageFormatException e) { throw Missing(Native.Library, e); }
                if (abi != Native.ExpectedAbiVersion)
                    throw new AerialLibraryNotFoundException(Native.Library, string.Format(
                        "libaerial was loaded as \"{0}\" but has ABI version {1}; this binding expects ABI {2}. "
                        + "Replace the native library in {3} with the one built from the same aerial release.",
                        Native.Library, abi, Native.ExpectedAbiVersion, PluginFolder), null);
                loaded = true;
            }
        }

        /// <summary>The package folder the native library goes in for the running platform.</summary>
        public static string PluginFolder
        {
            get
            {
#if UNITY_IOS
                return "Runtime/Plugins/iOS (libaerial.a, linked statically: DllImport \"__Internal\")";
#elif UNITY_WEBGL
                return "Runtime/Plugins/WebGL (libaerial.a or .bc built with emscripten: DllImport \"__Internal\")";
#elif UNITY_ANDROID
                return "Runtime/Plugins/Android/arm64-v8a (libaerial.so)";
#else
                string cpu = IntPtr.Size == 8 ? "x86_64" : "x86";
                switch (Environment.OSVersion.Platform)
                {
                    case PlatformID.Win32NT: return "Runtime/Plugins/Windows/" + cpu + " (aerial.dll)";
                    case PlatformID.MacOSX: return "Runtime/Plugins/macOS (libaerial.dylib)";
                    default:
                        return Directory.Exists("/System/Library/Frameworks")
                                   ? "Runtime/Plugins/macOS (libaerial.dylib)"
                                   : "Runtime/Plugins/Linux/" + cpu + " (libaerial.so)";
                }
#endif
            }
        }

        /// <summary>The exception EnsureLoaded throws for a library that could not be loaded
        /// under libraryName (public for tests and for code with its own DllImports).</summary>
        public static AerialLibraryNotFoundException Missing(string libraryName, Exception inner)
        {
            string what = inner is EntryPointNotFoundException
                              ? "was found but lacks a function this binding needs (an older or foreign library)"
                              : inner is BadImageFormatException
                                    ? "was found but is for another platform or CPU"
                                    : "was not found";
            string message = string.Format(
                "libaerial (DllImport name \"{0}\") {1}. The runtime looked for \"{0}\": libaerial.so on "
                + "Linux and Android, libaerial.dylib on macOS, aerial.dll on Windows; \"__Internal\" means "
                + "linked statically into the player (iOS, WebGL). In Unity put it in the package's {2} and "
                + "set its platform and CPU in the plug-in's import settings; outside Unity put it next to "
                + "the application or on LD_LIBRARY_PATH / DYLD_LIBRARY_PATH / PATH. Build it from the aerial "
                + "sources: cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build "
                + "--target aerial (gives build/libaerial.so; see Runtime/Plugins/README.md). Runtime's "
                + "message: {3}",
                libraryName, what, PluginFolder, inner == null ? "(none)" : inner.Message);
            return new AerialLibraryNotFoundException(libraryName, message, inner);
        }
    }

    // ------------------------------------------------------------------------------------------
    // Images: managed pixels, pinned while a call runs
    // ------------------------------------------------------------------------------------------
    /// <summary>An image in managed memory, rows packed (StrideBytes = Width × BytesPerPixel):
    /// Bytes for the 8-bit formats (RGB8, RGBA8, BGR8, R8), Floats for the float ones (RGB32F,
    /// RGBA32F, R32F). Row 0 is the top row. Passed to the library as a pinned aerial_image_view.</summary>
    public sealed class Image
    {
        public int Width { get; private set; }
        public int Height { get; private set; }
        public PixelFormat Format { get; private set; }
        public TransferFunction Transfer { get; private set; }
        /// <summary>Pixels of an 8-bit format (null for float formats).</summary>
        public byte[] Bytes { get; private set; }
        /// <summary>Pixels of a float format (null for 8-bit formats).</summary>
        public float[] Floats { get; private set; }

        public static int BytesPerPixel(PixelFormat format)
        {
            switch (format)
            {
                case PixelFormat.Rgb8: case PixelFormat.Bgr8: return 3;
                case PixelFormat.Rgba8: return 4;
                case PixelFormat.R8: return 1;
                case PixelFormat.Rgb32F: return 12;
                case PixelFormat.Rgba32F: return 16;
                case PixelFormat.R32F: return 4;
                default: throw new ArgumentException("unknown pixel format " + (int)format, "format");
            }
        }

        public static bool IsFloat(PixelFormat format)
        {
            return format == PixelFormat.Rgb32F || format == PixelFormat.Rgba32F || format == PixelFormat.R32F;
        }

        public int BytesPerPixelOfFormat { get { return BytesPerPixel(Format); } }
        public int Channels { get { return IsFloat(Format) ? BytesPerPixel(Format) / 4 : BytesPerPixel(Format); } }
        public long StrideBytes { get { return (long)Width * BytesPerPixel(Format); } }

        /// <summary>A zeroed image. transfer defaults to sRGB for 8-bit colour, linear otherwise.</summary>
        public Image(int width, int height, PixelFormat format, TransferFunction? transfer = null)
        {
            Init(width, height, format, transfer);
            long n = (long)width * height * BytesPerPixel(format);
            if (IsFloat(format)) Floats = new float[n / 4];
            else Bytes = new byte[n];
        }

        /// <summary>Wraps (does not copy) float pixels: width×height×channels of the format.</summary>
        public Image(float[] pixels, int width, int height, PixelFormat format = PixelFormat.Rgb32F)
        {
            if (pixels == null) throw new ArgumentNullException("pixels");
            if (!IsFloat(format)) throw new ArgumentException("float pixels need RGB32F, RGBA32F or R32F", "format");
            Init(width, height, format, TransferFunction.Linear);
            if (pixels.Length != (long)width * height * (BytesPerPixel(format) / 4))
                throw new ArgumentException(string.Format("pixels holds {0} floats; {1}×{2} {3} needs {4}", pixels.Length,
                                                          width, height, format, (long)width * height * (BytesPerPixel(format) / 4)), "pixels");
            Floats = pixels;
        }

        /// <summary>Wraps (does not copy) 8-bit pixels: width×height×channels of the format.</summary>
        public Image(byte[] pixels, int width, int height, PixelFormat format = PixelFormat.Rgb8,
                     TransferFunction transfer = TransferFunction.Srgb)
        {
            if (pixels == null) throw new ArgumentNullException("pixels");
            if (IsFloat(format)) throw new ArgumentException("byte pixels need RGB8, RGBA8, BGR8 or R8", "format");
            Init(width, height, format, transfer);
            if (pixels.Length != (long)width * height * BytesPerPixel(format))
                throw new ArgumentException(string.Format("pixels holds {0} bytes; {1}×{2} {3} needs {4}", pixels.Length,
                                                          width, height, format, (long)width * height * BytesPerPixel(format)), "pixels");
            Bytes = pixels;
        }

        void Init(int width, int height, PixelFormat format, TransferFunction? transfer)
        {
            if (width <= 0 || height <= 0) throw new ArgumentException("width and height must be positive");
            BytesPerPixel(format);
            Width = width;
            Height = height;
            Format = format;
            Transfer = transfer ?? (IsFloat(format) || format == PixelFormat.R8 ? TransferFunction.Linear : TransferFunction.Srgb);
        }

        /// <summary>Load PNG/JPEG (8-bit sRGB → RGB8/RGBA8) or EXR (linear → RGB32F/RGBA32F/R32F) by
        /// extension (aerial_image_load), copied into managed memory.</summary>
        public static Image Load(string path)
        {
            if (path == null) throw new ArgumentNullException("path");
            Loader.EnsureLoaded();
            ImageHandle image;
            Api.Check(Native.aerial_image_load_default(IntPtr.Zero, Api.Utf8(path, "path"), out image), "aerial_image_load");
            using (image) return FromNative(image.Borrow());
        }

        /// <summary>Load with the context's pixel limit (aerial_context_options.max_image_pixels)
        /// instead of the default one.</summary>
        public static Image Load(string path, Context context)
        {
            if (path == null) throw new ArgumentNullException("path");
            if (context == null) throw new ArgumentNullException("context");
            ImageHandle image;
            Api.Check(Native.aerial_image_load(context.Handle, Api.Utf8(path, "path"), out image), "aerial_image_load");
            using (image) return FromNative(image.Borrow());
        }

        /// <summary>A managed copy of a view (an ImageHandle's Borrow(); the image is not
        /// released here).</summary>
        public static Image FromNative(ImageView v)
        {
            var img = new Image(v.Width, v.Height, (PixelFormat)v.Format, (TransferFunction)v.Transfer);
            int row = v.Width * BytesPerPixel(img.Format);
            for (int y = 0; y < v.Height; ++y)
            {
                var src = new IntPtr(v.Data.ToInt64() + y * v.StrideBytes);
                if (img.Floats != null) Marshal.Copy(src, img.Floats, y * (row / 4), row / 4);
                else Marshal.Copy(src, img.Bytes, y * row, row);
            }
            return img;
        }

        /// <summary>Save as PNG/JPEG (8-bit, or float encoded to sRGB) or EXR (float, or 8-bit decoded
        /// to linear) by extension (aerial_image_save).</summary>
        public void Save(string path) { Save(path, ImageSaveOptions.Defaults()); }

        /// <summary>Save with the encoders' settings (EXR compression, PNG level, JPEG quality,
        /// threads; ImageSaveOptions.Defaults() then change fields).</summary>
        public void Save(string path, ImageSaveOptions options)
        {
            if (path == null) throw new ArgumentNullException("path");
            Loader.EnsureLoaded();
            using (var pin = Pin())
            {
                var v = pin.View;
                Api.Check(Native.aerial_image_save(Api.Utf8(path, "path"), ref v, ref options), "aerial_image_save");
            }
        }

        /// <summary>Pins the pixels for the duration of a native call; View is valid until Dispose.</summary>
        public Pinned Pin() { return new Pinned(this); }

        public sealed class Pinned : IDisposable
        {
            GCHandle handle;
            public ImageView View;

            internal Pinned(Image image)
            {
                handle = GCHandle.Alloc(image.Floats != null ? (object)image.Floats : image.Bytes, GCHandleType.Pinned);
                View = new ImageView
                {
                    Data = handle.AddrOfPinnedObject(), Width = image.Width, Height = image.Height,
                    StrideBytes = image.StrideBytes, Format = (int)image.Format, Transfer = (int)image.Transfer,
                };
            }

            public void Dispose()
            {
                if (handle.IsAllocated) handle.Free();
                View.Data = IntPtr.Zero;
            }
        }

        internal void CheckSameSize(Image other, string name)
        {
            if (other != null && (other.Width != Width || other.Height != Height))
                throw new ArgumentException(string.Format("{0} is {1}×{2}; the image is {3}×{4}", name, other.Width,
                                                          other.Height, Width, Height), name);
        }
    }

    /// <summary>Pins a set of arrays/images for one native call.</summary>
    internal sealed class PinSet : IDisposable
    {
        readonly List<GCHandle> handles = new List<GCHandle>();
        readonly List<Image.Pinned> images = new List<Image.Pinned>();

        public IntPtr Array(object array)
        {
            if (array == null) return IntPtr.Zero;
            var h = GCHandle.Alloc(array, GCHandleType.Pinned);
            handles.Add(h);
            return h.AddrOfPinnedObject();
        }

        public ImageView View(Image image)
        {
            var p = image.Pin();
            images.Add(p);
            return p.View;
        }

        /// <summary>A pinned copy of an ImageView struct (for the const aerial_image_view* fields).</summary>
        public IntPtr ViewPointer(Image image)
        {
            if (image == null) return IntPtr.Zero;
            return Array(new[] { View(image) });
        }

        public IntPtr StructPointer<T>(T value) where T : struct { return Array(new[] { value }); }

        public void Dispose()
        {
            foreach (var p in images) p.Dispose();
            foreach (var h in handles) if (h.IsAllocated) h.Free();
        }
    }

    // ------------------------------------------------------------------------------------------
    // Sky frames: estimate, airlight, sun, sky rendering, names, projections, sun position
    // ------------------------------------------------------------------------------------------
    public static class Sky
    {
        static Projection ProjectionFor(Image image, Projection? projection)
        {
            if (projection.HasValue) return projection.Value;
            return Projection.Create(image.Width, image.Height);
        }

        /// <summary>Estimate T from a sky frame (aerial_turbidity_estimate). projection: null = the
        /// default fisheye-equidistant of the frame's size; skyMask: optional R8 mask (0 = not sky),
        /// same size. Throws AerialException (Status.NoData, NotConverged, …) on failure.</summary>
        public static Estimate EstimateTurbidity(Image sky, Direction sun, EstimateOptions? options = null,
                                                 Projection? projection = null, Image skyMask = null)
        {
            if (sky == null) throw new ArgumentNullException("sky");
            sky.CheckSameSize(skyMask, "skyMask");
            var o = options ?? EstimateOptions.Defaults();
            var p = ProjectionFor(sky, projection);
            using (var pins = new PinSet())
            {
                var v = pins.View(sky);
                var given = o;
                if (skyMask != null) o.SkyMask = pins.ViewPointer(skyMask);
                var r = EstimateResult.Defaults();
                Api.Check(Native.aerial_turbidity_estimate(ref v, ref p, sun, ref o, ref r), "aerial_turbidity_estimate");
                given.SkyMask = IntPtr.Zero;
                return new Estimate(r, given, sun);
            }
        }

        /// <summary>Estimate T from explicit samples (directions and relative luminances).</summary>
        public static Estimate EstimateTurbidity(Direction[] directions, double[] luminance, Direction sun,
                                                 EstimateOptions? options = null)
        {
            return Api.EstimateTurbiditySamples(directions, luminance, sun, options ?? EstimateOptions.Defaults());
        }

        /// <summary>Occluder mask of a whole-sky camera (aerial_sky_mask_compute): an R8 image, 255
        /// where the frames see the sky, 0 elsewhere (outside the view, dark occluders, vegetation).
        /// A series of frames keeps a pixel as sky when at least MinSkyFraction of them see it; pass
        /// the result as EstimateTurbidity's skyMask.</summary>
        public static Image SkyMask(Image[] frames, SkyMaskOptions? options = null, Projection? projection = null)
        {
            if (frames == null) throw new ArgumentNullException("frames");
            if (frames.Length == 0) throw new ArgumentException("give at least one frame", "frames");
            for (int i = 0; i < frames.Length; ++i)
            {
                if (frames[i] == null) throw new ArgumentNullException("frames[" + i + "]");
                frames[0].CheckSameSize(frames[i], "frames[" + i + "]");
            }
            var o = options ?? SkyMaskOptions.Defaults();
            var p = ProjectionFor(frames[0], projection);
            var mask = new Image(frames[0].Width, frames[0].Height, PixelFormat.R8, TransferFunction.Linear);
            using (var pins = new PinSet())
            {
                var views = new ImageView[frames.Length];
                for (int i = 0; i < frames.Length; ++i) views[i] = pins.View(frames[i]);
                var m = pins.View(mask);
                Api.Check(Native.aerial_sky_mask_compute(views, frames.Length, ref p, ref o, ref m), "aerial_sky_mask_compute");
            }
            return mask;
        }

        /// <summary>Airlight I∞ (linear RGB): the percentile of the horizon band (aerial_airlight_estimate).</summary>
        public static double[] EstimateAirlight(Image sky, Projection? projection = null, double bandRad = 10 * Math.PI / 180,
                                                double percentile = 95.0)
        {
            if (sky == null) throw new ArgumentNullException("sky");
            var p = ProjectionFor(sky, projection);
            var rgb = new double[3];
            using (var pins = new PinSet())
            {
                var v = pins.View(sky);
                Api.Check(Native.aerial_airlight_estimate(ref v, ref p, bandRad, percentile, rgb), "aerial_airlight_estimate");
            }
            return rgb;
        }

        /// <summary>Per-azimuth airlight ring (ringCount×3 floats, linear) for RenderOptions'
        /// airlight ring (aerial_airlight_ring_estimate).</summary>
        public static float[] EstimateAirlightRing(Image sky, int ringCount, Projection? projection = null,
                                                   double bandRad = 10 * Math.PI / 180, double percentile = 95.0)
        {
            if (sky == null) throw new ArgumentNullException("sky");
            if (ringCount <= 0) throw new ArgumentOutOfRangeException("ringCount");
            var p = ProjectionFor(sky, projection);
            var ring = new float[3 * ringCount];
            using (var pins = new PinSet())
            {
                var v = pins.View(sky);
                Api.Check(Native.aerial_airlight_ring_estimate(ref v, ref p, bandRad, percentile, ringCount, ring),
                          "aerial_airlight_ring_estimate");
            }
            return ring;
        }

        /// <summary>Find the sun in a sky frame (aerial_sun_detect); confidence ∈ [0, 1].</summary>
        public static Direction DetectSun(Image sky, out double confidence, Projection? projection = null)
        {
            if (sky == null) throw new ArgumentNullException("sky");
            var p = ProjectionFor(sky, projection);
            Direction sun;
            using (var pins = new PinSet())
            {
                var v = pins.View(sky);
                Api.Check(Native.aerial_sun_detect(ref v, ref p, out sun, out confidence), "aerial_sun_detect");
            }
            return sun;
        }

        /// <summary>Render a sky into image (RGB8/RGBA8/BGR8 sRGB or RGB32F/RGBA32F linear;
        /// aerial_sky_render). projection: null = fisheye of the image's size. Returns the peak Y (cd/m²).</summary>
        public static double Render(SkyRenderDesc desc, Image image, Projection? projection = null)
        {
            if (image == null) throw new ArgumentNullException("image");
            using (var pins = new PinSet())
            {
                desc.Projection = projection.HasValue ? pins.StructPointer(projection.Value) : IntPtr.Zero;
                var v = pins.View(image);
                double lmax;
                Api.Check(Native.aerial_sky_render(ref desc, ref v, out lmax), "aerial_sky_render");
                return lmax;
            }
        }

        /// <summary>A new linear RGB32F sky image of the given size.</summary>
        public static Image Render(SkyRenderDesc desc, int width, int height, Projection? projection = null)
        {
            var img = new Image(width, height, PixelFormat.Rgb32F);
            Render(desc, img, projection);
            return img;
        }

        /// <summary>Solar position (NREL SPA) at an ISO 8601 UTC time ("2013-05-27T03:00:00Z").</summary>
        public static SunPosition SunPosition(string utc, double latitudeDeg, double longitudeDeg, double elevationM = 0.0)
        {
            var q = SunQuery.Defaults();
            q.UnixTimeS = ParseUtc(utc);
            q.LatitudeDeg = latitudeDeg;
            q.LongitudeDeg = longitudeDeg;
            q.ElevationM = elevationM;
            return Api.SunPosition(q);
        }

        /// <summary>Seconds since the Unix epoch of an ISO 8601 UTC time (aerial_utc_parse).</summary>
        public static double ParseUtc(string utc)
        {
            if (utc == null) throw new ArgumentNullException("utc");
            Loader.EnsureLoaded();
            double t;
            Api.Check(Native.aerial_utc_parse(Api.Utf8(utc, "utc"), out t), "aerial_utc_parse");
            return t;
        }

        /// <summary>Read K and D from an OpenCV YAML/JSON calibration (kind becomes Kannala–Brandt).</summary>
        public static Projection LoadCalibration(Projection projection, string path)
        {
            if (path == null) throw new ArgumentNullException("path");
            Loader.EnsureLoaded();
            Api.Check(Native.aerial_projection_load_calibration(ref projection, Api.Utf8(path, "path")),
                      "aerial_projection_load_calibration");
            return projection;
        }

        /// <summary>The sky direction at pixel (x, y); false outside the projection's domain.</summary>
        public static bool PixelToDirection(Projection projection, double x, double y, out Direction direction)
        {
            Loader.EnsureLoaded();
            int valid;
            direction = new Direction();
            Api.Check(Native.aerial_projection_pixel_to_direction(ref projection, x, y, out direction, out valid),
                      "aerial_projection_pixel_to_direction");
            return valid != 0;
        }

        /// <summary>The pixel a direction lands on; false when outside the image.</summary>
        public static bool DirectionToPixel(Projection projection, Direction direction, out double x, out double y)
        {
            Loader.EnsureLoaded();
            int valid;
            Api.Check(Native.aerial_projection_direction_to_pixel(ref projection, direction, out x, out y, out valid),
                      "aerial_projection_direction_to_pixel");
            return valid != 0;
        }

        public static ScatteringModel ScatteringModelFromName(string name)
        {
            Loader.EnsureLoaded();
            int m;
            Api.Check(Native.aerial_scattering_model_from_name(Api.Utf8(name, "name"), out m), "aerial_scattering_model_from_name");
            return (ScatteringModel)m;
        }

        public static LutLayout LutLayoutFromName(string name)
        {
            Loader.EnsureLoaded();
            int m;
            Api.Check(Native.aerial_lut_layout_from_name(Api.Utf8(name, "name"), out m), "aerial_lut_layout_from_name");
            return (LutLayout)m;
        }

        public static ProjectionKind ProjectionFromName(string name)
        {
            Loader.EnsureLoaded();
            int m;
            Api.Check(Native.aerial_projection_kind_from_name(Api.Utf8(name, "name"), out m), "aerial_projection_kind_from_name");
            return (ProjectionKind)m;
        }

        public static string ProjectionName(ProjectionKind kind)
        {
            Loader.EnsureLoaded();
            return Api.Utf8(Native.aerial_projection_kind_name((int)kind));
        }

        public static string LutLayoutName(LutLayout layout)
        {
            Loader.EnsureLoaded();
            return Api.Utf8(Native.aerial_lut_layout_name((int)layout));
        }

        public static string ScatteringModelName(ScatteringModel model)
        {
            Loader.EnsureLoaded();
            return Api.Utf8(Native.aerial_scattering_model_name((int)model));
        }

        /// <summary>Write a filled RGBA32F LUT (Context.LutFill) as OpenEXR (aerial_lut_write_exr).</summary>
        public static void WriteLutExr(string path, LutDesc desc, float[] texels)
        {
            if (path == null) throw new ArgumentNullException("path");
            if (texels == null) throw new ArgumentNullException("texels");
            if (desc.TexelFormat != (int)TexelFormat.Rgba32F)
                throw new ArgumentException("float[] texels need TexelFormat.Rgba32F", "desc");
            ulong need = Api.LutSizeBytes(desc);
            if ((ulong)texels.Length * 4 < need)
                throw new ArgumentException(string.Format("texels holds {0} floats; the LUT needs {1}", texels.Length, need / 4), "texels");
            using (var pins = new PinSet())
                Api.Check(Native.aerial_lut_write_exr(ref desc, pins.Array(texels), Api.Utf8(path, "path")), "aerial_lut_write_exr");
        }
    }

    /// <summary>Eq. 16, its inverse and Eq. 18 on managed images (aerial_render_apply / _remove / _transfer).
    /// src: RGB8/RGBA8/BGR8 (sRGB or linear) or RGB32F/RGBA32F (linear); depth: R32F metres, same size
    /// (0 or +inf: no geometry); dst: same size and format as src (may be src: in place).
    /// mask (R8), viewAzimuth (R32F) and airlightRing (ringCount×3 floats) are optional and set
    /// the RenderOptions' pointer fields for the call.</summary>
    public static class Render
    {
        delegate Status Call(ref ImageView src, ref ImageView depth, ref ImageView dst, ref RenderOptions o, ref RenderReport r);

        static RenderReport Run(string function, Image src, Image depth, Image dst, RenderOptions? options, Image mask,
                                Image viewAzimuth, float[] airlightRing, Call call)
        {
            if (src == null) throw new ArgumentNullException("src");
            if (depth == null) throw new ArgumentNullException("depth");
            if (dst == null) throw new ArgumentNullException("dst");
            src.CheckSameSize(depth, "depth");
            src.CheckSameSize(dst, "dst");
            src.CheckSameSize(mask, "mask");
            src.CheckSameSize(viewAzimuth, "viewAzimuth");
            if (airlightRing != null && (airlightRing.Length == 0 || airlightRing.Length % 3 != 0))
                throw new ArgumentException("airlightRing must hold ringCount×3 floats", "airlightRing");
            var o = options ?? RenderOptions.Defaults();
            var report = RenderReport.Defaults();
            using (var pins = new PinSet())
            {
                var s = pins.View(src);
                var d = pins.View(depth);
                var t = ReferenceEquals(dst, src) ? s : pins.View(dst);
                if (mask != null) o.Mask = pins.ViewPointer(mask);
                if (viewAzimuth != null) o.ViewAzimuth = pins.ViewPointer(viewAzimuth);
                if (airlightRing != null)
                {
                    o.AirlightRingRgb = pins.Array(airlightRing);
                    o.AirlightRingCount = airlightRing.Length / 3;
                }
                Api.Check(call(ref s, ref d, ref t, ref o, ref report), function);
            }
            return report;
        }

        /// <summary>Eq. 16: dst = src·Γ + I∞·(1 − Γ); I∞ from options.AirlightRgb (SetAirlight).</summary>
        public static RenderReport Apply(Context context, Atmosphere atmosphere, Image src, Image depth, Image dst,
                                         RenderOptions? options = null, Image mask = null, Image viewAzimuth = null,
                                         float[] airlightRing = null)
        {
            if (context == null) throw new ArgumentNullException("context");
            var h = context.Handle;
            return Run("aerial_render_apply", src, depth, dst, options, mask, viewAzimuth, airlightRing,
                       (ref ImageView s, ref ImageView d, ref ImageView t, ref RenderOptions o, ref RenderReport r) =>
                           Native.aerial_render_apply(h, ref atmosphere, ref s, ref d, ref t, ref o, ref r));
        }

        /// <summary>Eq. 16 into a new image of src's size and format.</summary>
        public static Image Apply(Context context, Atmosphere atmosphere, Image src, Image depth, RenderOptions? options = null)
        {
            var dst = new Image(src.Width, src.Height, src.Format, src.Transfer);
            Apply(context, atmosphere, src, depth, dst, options);
            return dst;
        }

        /// <summary>Inverse Eq. 16 (haze removal), Γ floored at options.RemoveGammaFloor.</summary>
        public static RenderReport Remove(Context context, Atmosphere atmosphere, Image src, Image depth, Image dst,
                                          RenderOptions? options = null, Image mask = null, Image viewAzimuth = null,
                                          float[] airlightRing = null)
        {
            if (context == null) throw new ArgumentNullException("context");
            var h = context.Handle;
            return Run("aerial_render_remove", src, depth, dst, options, mask, viewAzimuth, airlightRing,
                       (ref ImageView s, ref ImageView d, ref ImageView t, ref RenderOptions o, ref RenderReport r) =>
                           Native.aerial_render_remove(h, ref atmosphere, ref s, ref d, ref t, ref o, ref r));
        }

        public static Image Remove(Context context, Atmosphere atmosphere, Image src, Image depth, RenderOptions? options = null)
        {
            var dst = new Image(src.Width, src.Height, src.Format, src.Transfer);
            Remove(context, atmosphere, src, depth, dst, options);
            return dst;
        }

        /// <summary>Eq. 18: src seen through `from` (airlight options.AirlightRgb) re-rendered as seen
        /// through `to` (options.TargetAirlightRgb, SetTargetAirlight).</summary>
        public static RenderReport Transfer(Context context, Atmosphere from, Atmosphere to, Image src, Image depth,
                                            Image dst, RenderOptions? options = null, Image mask = null)
        {
            if (context == null) throw new ArgumentNullException("context");
            var h = context.Handle;
            return Run("aerial_render_transfer", src, depth, dst, options, mask, null, null,
                       (ref ImageView s, ref ImageView d, ref ImageView t, ref RenderOptions o, ref RenderReport r) =>
                           Native.aerial_render_transfer(h, ref from, ref to, ref s, ref d, ref t, ref o, ref r));
        }

        public static Image Transfer(Context context, Atmosphere from, Atmosphere to, Image src, Image depth,
                                     RenderOptions? options = null)
        {
            var dst = new Image(src.Width, src.Height, src.Format, src.Transfer);
            Transfer(context, from, to, src, depth, dst, options);
            return dst;
        }
    }

    /// <summary>Camera capture (libcamera, in the media component libaerial_media.so next to
    /// libaerial; Linux builds with AERIAL_WITH_LIBCAMERA only).</summary>
    public static class Capture
    {
        public static bool Available { get { Loader.EnsureLoaded(); return Native.aerial_capture_available() != 0; } }

        public static string[] CameraIds()
        {
            Loader.EnsureLoaded();
            long n;
            Api.Check(Native.aerial_capture_camera_count(out n), "aerial_capture_camera_count");
            var ids = new string[n];
            var buf = new byte[512];
            for (long i = 0; i < n; ++i)
            {
                Api.Check(Native.aerial_capture_camera_id(i, buf, buf.Length), "aerial_capture_camera_id");
                int z = Array.IndexOf(buf, (byte)0);
                ids[i] = Encoding.UTF8.GetString(buf, 0, z < 0 ? buf.Length : z);
            }
            return ids;
        }

        public static Image Frame(int index, int timeoutMs = 5000)
        {
            Loader.EnsureLoaded();
            ImageHandle image;
            Api.Check(Native.aerial_capture_frame(index, timeoutMs, out image), "aerial_capture_frame");
            using (image) return Image.FromNative(image.Borrow());
        }
    }
}
