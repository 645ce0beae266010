// The post-process hook that applies Eq. 16 from the depth buffer: a camera component that blits
// the frame through the Hidden/Aerial/Haze material (Shaders/AerialHaze.shader), which reads
// _CameraDepthTexture, turns it into a view distance (aerial_view_distance with the camera's
// inverse projection; UNITY_REVERSED_Z handled by aerial.hlsl) and mixes in the airlight with Γ
// from the global _AerialLut of an AerialAttenuationSource.
//   Built-in render pipeline: add this to the camera (OnRenderImage).
//   URP: OnRenderImage is not called. Use the same material from a blit renderer feature after
//   the opaques / before post-processing (URP 12 / Unity 2021.3 has no built-in full-screen pass
//   feature; URP 14+ has "Full Screen Pass Renderer Feature"), with "Depth Texture" on in the URP
//   asset, and call SetCameraProperties(material, camera) every frame.
using UnityEngine;

namespace Aerial.Unity
{
    [AddComponentMenu("Aerial/Aerial Haze (Blit)")]
    [RequireComponent(typeof(Camera))]
    public sealed class AerialHazeBlit : MonoBehaviour
    {
        public const string ShaderName = "Hidden/Aerial/Haze";
        public const string InverseProjectionProperty = "_AerialInverseProjection";

        [Tooltip("Hidden/Aerial/Haze (found by name when empty)")]
        public Shader hazeShader;
        Material material;
        Camera cam;

        void OnEnable()
        {
            cam = GetComponent<Camera>();
            cam.depthTextureMode |= DepthTextureMode.Depth;
            if (hazeShader == null) hazeShader = Shader.Find(ShaderName);
            if (hazeShader == null)
            {
                Debug.LogError("aerial: shader " + ShaderName + " not found (Shaders/AerialHaze.shader of the package)", this);
                enabled = false;
                return;
            }
            material = new Material(hazeShader);
            material.name = "aerial haze";
        }

        void OnDisable()
        {
            if (material != null)
            {
                if (Application.isPlaying) Destroy(material);
                else DestroyImmediate(material);
            }
            material = null;
        }

        /// <summary>The per-camera inputs of the haze shader: the inverse of the camera's
        /// (OpenGL-convention, not reversed) projection matrix. aerial.hlsl is included with
        /// AERIAL_DEPTH_ZERO_TO_ONE 0 for it and undoes reversed Z itself.</summary>
        public static void SetCameraProperties(Material material, Camera camera)
        {
            material.SetMatrix(InverseProjectionProperty, camera.projectionMatrix.inverse);
        }

        void OnRenderImage(RenderTexture source, RenderTexture destination)
        {
            if (material == null)
            {
                Graphics.Blit(source, destination);
                return;
            }
            SetCameraProperties(material, cam);
            Graphics.Blit(source, destination, material);
        }
    }
}
