// Editor tools: Tools ▸ Aerial ▸ Check Native Library (loads libaerial and says its version, or
// where to put it), and an inspector for AerialAttenuationSource that shows the tracked T, the
// LUT and the last tracker error.
using System;
using UnityEditor;
using UnityEngine;

namespace Aerial.Unity.Editor
{
    public static class AerialMenu
    {
        [MenuItem("Tools/Aerial/Check Native Library")]
        public static void CheckNativeLibrary()
        {
            EditorUtility.DisplayDialog("aerial", Describe(), "OK");
        }

        /// <summary>"libaerial 0.1.0 (ABI 1) …", or the loader's message when it is missing.</summary>
        public static string Describe()
        {
            try
            {
                Aerial.Loader.EnsureLoaded();
                return string.Format("libaerial {0} (ABI {1}) loaded as \"{2}\"; {3} built-in camera responses.",
                                     Aerial.Api.VersionString, Aerial.Api.AbiVersion, Aerial.Native.Library,
                                     Aerial.Api.Cameras().Length);
            }
            catch (Aerial.AerialLibraryNotFoundException e)
            {
                return e.Message;
            }
            catch (Exception e)
            {
                return "aerial: " + e.Message;
            }
        }
    }

    [CustomEditor(typeof(AerialAttenuationSource))]
    public sealed class AerialAttenuationSourceEditor : UnityEditor.Editor
    {
        public override void OnInspectorGUI()
        {
            DrawDefaultInspector();
            var source = (AerialAttenuationSource)target;
            EditorGUILayout.Space();
            if (!Application.isPlaying)
            {
                EditorGUILayout.HelpBox("Enter Play Mode to see the tracked turbidity.", MessageType.Info);
                return;
            }
            EditorGUILayout.LabelField("LUT turbidity", source.LutTurbidity.ToString("F3"));
            if (source.LastResult != null)
            {
                var r = source.LastResult;
                EditorGUILayout.LabelField("Filtered T ± σ", r.Turbidity.ToString("F3") + " ± " + r.TurbiditySigma.ToString("F3"));
                EditorGUILayout.LabelField("Last frame estimated", r.IsEstimated ? "yes" : "no (skipped: sky unchanged)");
            }
            if (source.LastError != null) EditorGUILayout.HelpBox(source.LastError, MessageType.Warning);
            if (source.Lut != null) EditorGUILayout.ObjectField("LUT", source.Lut, typeof(Texture2D), false);
            if (GUILayout.Button("Check Native Library")) AerialMenu.CheckNativeLibrary();
        }

        public override bool RequiresConstantRepaint() { return Application.isPlaying; }
    }
}
