// Sample: keep the haze of a scene in step with a sky camera. Each frame it puts the sun where it
// is at the given place and UTC time (aerial_sun_position_compute), hands it to the scene's
// AerialAttenuationSource, whose tracker estimates T from the sky texture and refills the LUT
// when T moved, and can estimate the horizon airlight from the same frame.
// Set up: an AerialAttenuationSource with a readable upward-fisheye sky texture (north at the top,
// Read/Write enabled), this component next to it, and AerialHazeBlit on the camera.
using System;
using Aerial;
using Aerial.Unity;
using UnityEngine;

[AddComponentMenu("Aerial/Samples/Sky Tracker Sample")]
[RequireComponent(typeof(AerialAttenuationSource))]
public sealed class AerialSkyTrackerSample : MonoBehaviour
{
    [Tooltip("Where the sky camera is (degrees, north and east positive)")]
    public float latitudeDeg = 35.66f;
    public float longitudeDeg = 139.68f;
    [Tooltip("UTC time of the first frame (ISO 8601); the scene's time runs on from it")]
    public string startUtc = "2013-05-27T03:00:00Z";
    [Tooltip("Estimate the airlight I∞ from the sky texture's horizon band once at start")]
    public bool airlightFromSky = true;

    AerialAttenuationSource source;
    double startUnixS;

    void Start()
    {
        source = GetComponent<AerialAttenuationSource>();
        try
        {
            startUnixS = Sky.ParseUtc(startUtc);
            UpdateSun();
            if (airlightFromSky && source.skyTexture != null)
            {
                Aerial.Image sky = AerialLutTexture.ToImage(source.skyTexture);
                double[] a = Sky.EstimateAirlight(sky);   // linear RGB, the frame's scale
                source.airlight = new Color((float)a[0], (float)a[1], (float)a[2], 1f);
                Estimate e = Sky.EstimateTurbidity(sky, source.Sun);
                foreach (string w in e.Warnings) Debug.LogWarning("aerial: " + w, this);
                source.SetTurbidity(e.AttenuationTurbidity);  // a first T before the tracker's
            }
        }
        catch (AerialLibraryNotFoundException e)
        {
            Debug.LogError(e.Message, this);  // says where libaerial goes (Runtime/Plugins/<platform>)
            enabled = false;
        }
        catch (AerialException e)
        {
            Debug.LogWarning("aerial: " + e.Message, this);
        }
    }

    void Update() { UpdateSun(); }

    void UpdateSun()
    {
        var q = SunQuery.Defaults();
        q.UnixTimeS = startUnixS + Time.timeAsDouble;
        q.LatitudeDeg = latitudeDeg;
        q.LongitudeDeg = longitudeDeg;
        SunPosition p = Api.SunPosition(q);
        if (p.ZenithRad < Math.PI / 2)   // the sky models need the sun above the horizon
            source.Sun = new Direction(p.ZenithRad, p.AzimuthRad);
    }
}
