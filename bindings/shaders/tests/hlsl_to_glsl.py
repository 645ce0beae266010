#!/usr/bin/env python3
"""Translate the arithmetic of aerial.hlsl into GLSL so that the LUT render test can run the HLSL
mapping on Mesa too (there is no D3D or Vulkan driver here). Only what aerial.hlsl uses is
handled: float2/3/4 and float4x4 types, saturate(), mul(M, v). The texture fetch
aerial_lut_gamma (Texture2D/SamplerState) is replaced by a GLSL one that calls the translated
aerial_lut_uv, so the mapping under test is the HLSL one.
Usage: hlsl_to_glsl.py aerial.hlsl > out.glsl"""
import re
import sys


def replace_call(src, name, fmt):
    """Replace name(args) with fmt.format(*args), args split at top-level commas."""
    out, i = [], 0
    pat = re.compile(r"\b%s\s*\(" % name)
    while True:
        m = pat.search(src, i)
        if not m:
            out.append(src[i:])
            return "".join(out)
        out.append(src[i:m.start()])
        depth, j, args, start = 1, m.end(), [], m.end()
        while depth:
            c = src[j]
            if c == "(":
                depth += 1
            elif c == ")":
                depth -= 1
            elif c == "," and depth == 1:
                args.append(src[start:j])
                start = j + 1
            j += 1
        args.append(src[start:j - 1])
        out.append(fmt.format(*[replace_call(a.strip(), name, fmt) for a in args]))
        i = j


def main():
    src = open(sys.argv[1], encoding="utf-8").read()
    # drop the texture fetch: HLSL-only objects
    src, n = re.subn(r"\nfloat3 aerial_lut_gamma\(.*?\n}\n", "\n", src, flags=re.S)
    assert n == 1, "aerial_lut_gamma not found in the HLSL source"
    for h, g in (("float4x4", "mat4"), ("float2", "vec2"), ("float3", "vec3"), ("float4", "vec4")):
        src = re.sub(r"\b%s\b" % h, g, src)
    src = replace_call(src, "saturate", "clamp({0}, 0.0, 1.0)")
    src = replace_call(src, "mul", "(({0}) * ({1}))")
    src = src.replace("#endif  // AERIAL_HLSL_INCLUDED", "")
    src += """
vec3 aerial_lut_gamma(sampler2D lut, float distance_m, float row_parameter, int lut_layout,
                      float max_distance_m, vec2 row_range) {
  vec2 size = vec2(textureSize(lut, 0));
  return texture(lut, aerial_lut_uv(distance_m, row_parameter, lut_layout, size, max_distance_m,
                                    row_range)).rgb;
}
#endif
"""
    sys.stdout.write(src)


main()
