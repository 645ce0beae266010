// Compile-only stubs of the UnityEditor API the package's Editor scripts use (Unity 2021.3).
using System;
using UnityEngine;

namespace UnityEditor
{
    [AttributeUsage(AttributeTargets.Method, AllowMultiple = true)]
    public sealed class MenuItem : Attribute
    {
        public MenuItem(string itemName) { }
        public MenuItem(string itemName, bool isValidateFunction) { }
        public MenuItem(string itemName, bool isValidateFunction, int priority) { }
    }

    [AttributeUsage(AttributeTargets.Class)]
    public sealed class CustomEditor : Attribute { public CustomEditor(Type inspectedType) { } }

    public class Editor : ScriptableObjectStub
    {
        public UnityEngine.Object target { get { return null; } }
        public virtual void OnInspectorGUI() { }
        public bool DrawDefaultInspector() { return false; }
        public void Repaint() { }
        public virtual bool RequiresConstantRepaint() { return false; }
    }

    public class ScriptableObjectStub : UnityEngine.Object { }

    public static class EditorUtility
    {
        public static bool DisplayDialog(string title, string message, string ok) { return true; }
    }

    public static class EditorApplication { public static bool isPlaying { get { return false; } } }

    public enum MessageType { None = 0, Info = 1, Warning = 2, Error = 3 }

    public static class EditorGUILayout
    {
        public static void LabelField(string label, string label2) { }
        public static void LabelField(string label) { }
        public static void HelpBox(string message, MessageType type) { }
        public static void Space() { }
        public static UnityEngine.Object ObjectField(string label, UnityEngine.Object obj, Type objType, bool allowSceneObjects) { return obj; }
    }

    public static class GUILayoutStub { }
}

namespace UnityEngine
{
    public static class GUILayout
    {
        public static bool Button(string text) { return false; }
    }
}
