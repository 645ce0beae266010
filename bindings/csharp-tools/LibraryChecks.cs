// Checks run by bindings/csharp/run_tests.sh outside NUnit, as separate processes (libname is
// built with -define:LIBNAME_ONLY, without a reference to Aerial.dll, so that each variant loads):
//   LibraryChecks.exe libname AERIAL_DLL WANT   the DllImport name the compiled assembly uses
//                                               (__Internal for UNITY_IOS / UNITY_WEBGL players)
//   LibraryChecks.exe missing                   libaerial not on the search path: the first call
//                                               must throw AerialLibraryNotFoundException with a
//                                               message naming the library, the folder, the build
using System;
using System.Reflection;
using System.Runtime.InteropServices;

static class LibraryChecks
{
    static int Main(string[] args)
    {
        if (args.Length == 3 && args[0] == "libname")
        {
            var asm = Assembly.LoadFrom(args[1]);
            var native = asm.GetType("Aerial.Native", true);
            var constant = (string)native.GetField("Library").GetRawConstantValue();
            var m = native.GetMethod("aerial_abi_version");
            var dll = (DllImportAttribute)Attribute.GetCustomAttribute(m, typeof(DllImportAttribute));
            string used = dll != null ? dll.Value : "(no DllImport)";
            bool ok = constant == args[2] && used == args[2];
            Console.WriteLine("{0} {1}: Native.Library \"{2}\", DllImport(\"{3}\"), want \"{4}\"", ok ? "ok  " : "FAIL",
                              System.IO.Path.GetFileName(args[1]), constant, used, args[2]);
            return ok ? 0 : 1;
        }
#if !LIBNAME_ONLY
        if (args.Length == 1 && args[0] == "missing")
        {
            try
            {
                using (new Aerial.Context()) { }
                Console.WriteLine("FAIL libaerial was found (the check needs it off the search path)");
                return 1;
            }
            catch (Aerial.AerialLibraryNotFoundException e)
            {
                string[] want = { "\"aerial\"", "Runtime/Plugins/", "libaerial.so", "cmake --build", "--target aerial" };
                foreach (var w in want)
                    if (!e.Message.Contains(w))
                    {
                        Console.WriteLine("FAIL the message lacks \"" + w + "\": " + e.Message);
                        return 1;
                    }
                if (!(e.InnerException is DllNotFoundException) || e.LibraryName != "aerial")
                {
                    Console.WriteLine("FAIL inner exception / LibraryName: " + e.InnerException + " " + e.LibraryName);
                    return 1;
                }
                // a second call throws the same clear exception (not a bare DllNotFoundException)
                try { Aerial.EstimateOptions.Defaults(); }
                catch (Aerial.AerialLibraryNotFoundException) { Console.WriteLine("ok   missing library: " + e.Message); return 0; }
                Console.WriteLine("FAIL second call did not throw AerialLibraryNotFoundException");
                return 1;
            }
        }
#endif
        Console.Error.WriteLine("usage: LibraryChecks.exe libname AERIAL_DLL WANT | missing");
        return 2;
    }
}
