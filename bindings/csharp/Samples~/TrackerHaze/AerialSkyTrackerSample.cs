// Sample: keep the haze of a scene in step with a sky camera. Each frame it puts the sun where it
// is at the given place and UTC time (aerial_sun_position_compute) and hands it to the scene's
// AerialAttenuationSource, whose tracker estimates T from the sky texture. The tracker's result
// is the whole frame flow: when LutRebuilt the LUT is refilled with result.Atmosphere (T, height,
// model), and the airlight is result's filtered AirlightRgb — nothing is restated here.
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
    [Tooltip("Take the airlight I∞ from the tracker (the sky texture's horizon band, filtered)")]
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
            source.airlightFromTracker = airlightFromSky;
            if (source.skyTexture != null)
            {
                // The first frame now (the source would feed it on its first Update anyway):
                // refills the LUT with the result's atmosphere and takes its airlight.
                if (!source.Feed(AerialLutTexture.ToImage(source.skyTexture), source.Sun, 0.0))
                    Debug.LogWarning("aerial: " + source.LastError, this);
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
