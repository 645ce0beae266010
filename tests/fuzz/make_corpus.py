#!/usr/bin/env python3
"""Regenerates the seed corpora of the fuzz targets, one seed per hostile input (standard library
only). Each seed is committed under tests/fuzz/corpus/<target>/ and named after the input it
replays; the driver (standalone_main.cpp, or libFuzzer) runs every seed first, then mutates them.

    python3 tests/fuzz/make_corpus.py        # rewrites the generated seeds in place

fuzz_attenuation and fuzz_camera_csv keep their hand-written seeds.
"""
import os
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
CORPUS = os.path.join(HERE, "corpus")


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# --- fuzz_image_load: a selector byte (0 PNG, 1 JPEG, 2 EXR) then the file ----------------------
def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(w, h, pixels=None):
    """An 8-bit RGB PNG; with pixels=None only a few IDAT bytes (a header that claims w×h)."""
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    if pixels is None:
        idat = b"\x78\x9c\x63\x00\x00\x00\x01\x00\x01"
    else:
        raw = b"".join(b"\x00" + pixels[y * w * 3:(y + 1) * w * 3] for y in range(h))
        idat = zlib.compress(raw)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", idat) +
            png_chunk(b"IEND", b""))


def jpeg_header(w, h):
    """SOI, APP0, a baseline SOF0 claiming w×h, SOS, a few bytes, EOI."""
    s = b"\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00"
    s += b"\xFF\xC0\x00\x11\x08" + struct.pack(">HH", h, w)
    s += b"\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01"
    s += b"\xFF\xDA\x00\x0C\x03\x01\x00\x02\x11\x03\x11\x00\x3F\x00"
    return s + b"\x12\x34\x56\x78\xFF\xD9"


def exr_attr(name, kind, value):
    return name + b"\0" + kind + b"\0" + struct.pack("<i", len(value)) + value


def exr(w, h, y0=0, with_pixels=True):
    """A scanline EXR of FLOAT B, G, R, uncompressed (one line per chunk), data window starting at
    (0, y0). Without pixels: the header and its offset table only (claims w×h, ~10 KB)."""
    ch = b"".join(n + b"\0" + struct.pack("<i", 2) + b"\0\0\0\0" + struct.pack("<ii", 1, 1)
                  for n in (b"B", b"G", b"R")) + b"\0"
    box = struct.pack("<iiii", 0, y0, w - 1, y0 + h - 1)
    head = b"\x76\x2f\x31\x01\x02\x00\x00\x00"
    head += exr_attr(b"channels", b"chlist", ch)
    head += exr_attr(b"compression", b"compression", b"\x00" if with_pixels else b"\x03")
    head += exr_attr(b"dataWindow", b"box2i", box)
    head += exr_attr(b"displayWindow", b"box2i", box)
    head += exr_attr(b"lineOrder", b"lineOrder", b"\0")
    head += exr_attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1.0))
    head += exr_attr(b"screenWindowCenter", b"v2f", b"\0" * 8)
    head += exr_attr(b"screenWindowWidth", b"float", struct.pack("<f", 1.0))
    head += b"\0"
    if not with_pixels:
        blocks = (h + 15) // 16
        first = len(head) + 8 * blocks
        return head + struct.pack("<Q", first) * blocks
    line = 3 * 4 * w
    first = len(head) + 8 * h
    table = b"".join(struct.pack("<Q", first + y * (8 + line)) for y in range(h))
    chunks = b""
    for y in range(h):
        row = b"".join(struct.pack("<f", 0.1 * (c + 1) + 0.01 * x + 0.001 * y)
                       for c in range(3) for x in range(w))
        chunks += struct.pack("<ii", y0 + y, line) + row
    return head + table + chunks


def image_seeds():
    t = "fuzz_image_load"
    write(t, "png_ok_4x3.png", b"\x00" + png(4, 3, bytes(range(36))))
    write(t, "jpg_header_20000.jpg", b"\x01" + jpeg_header(20000, 20000))  # beyond the pixel limit
    write(t, "jpg_header_65535.jpg", b"\x01" + jpeg_header(65535, 65535))  # beyond the pixel limit
    write(t, "exr_ok_4x3.exr", b"\x02" + exr(4, 3))
    write(t, "exr_window_y1e9.exr", b"\x02" + exr(4, 3, y0=10 ** 9))  # data window far away
    for n in (20000, 65536, 100000):  # headers claiming n×n pixels
        write(t, "png_header_%d.png" % n, b"\x00" + png(n, n))
        write(t, "exr_header_%d.exr" % n, b"\x02" + exr(n, n, with_pixels=False))
    # The classes of the hostile corpus (hostile_corpus.py, which holds their builders): stray
    # bytes before a huge SOF, other formats under a PNG or JPEG name, a truncated image with its
    # end marker, a depth EXR whose channels name no image.
    import hostile_corpus as h
    write(t, "jpg_sof_30000_stray_007f.jpg", b"\x01" + h.jpeg_sof(30000, 30000, 0xC0, b"\x00\x7f"))
    write(t, "jpg_sof2_30000_stray_007f.jpg",
          b"\x01" + h.jpeg_sof(30000, 30000, 0xC2, b"\x00\x7f"))
    for kind, data in [("webp", h.webp_lossless()), ("bmp", h.bmp()), ("tiff", h.tiff()),
                       ("jp2", h.jp2()), ("gif", h.gif())]:
        write(t, "%s_named_png.png" % kind, b"\x00" + data)
        write(t, "%s_named_jpg.jpg" % kind, b"\x01" + data)
    write(t, "png_bad_ancillary_crc.png", b"\x00" + h.png_bad_ancillary_crc())
    write(t, "jpg_truncated_with_eoi.jpg", b"\x01" + h.jpeg_sof(64, 64)[:120] + b"\xff\xd9")
    write(t, "exr_channels_a_depth.exr", b"\x02" + h.exr_channels(4, 3, {"A": 1.0, "depth": 9.0}))
    write(t, "exr_channels_a_z.exr", b"\x02" + h.exr_channels(4, 3, {"A": 1.0, "Z": 9.0}))


# --- fuzz_cli_args: arguments separated by newlines ------------------------------------------------
def cli_seeds():
    t = "fuzz_cli_args"
    seeds = {
        "row02_format_in_output.txt": ["-o", "cap_%s%n%x.png"],
        "row10_size_wraps.txt": ["--size", "4294967306"],
        "row11_model_without_value.txt": ["sky.png", "--model"],
        "row11_repeated_flag.txt": ["--turbidity", "3", "--turbidity", "4"],
        "row11_negative_airlight.txt": ["--airlight", "-1,1,1"],
        "row11_airlight_above_flt_max.txt": ["--airlight=1e39,1,1"],
        "valid_estimate.txt": ["sky.png", "--projection", "equirectangular", "--fov-deg", "180",
                               "--sky-model", "hosek-wilkie", "--ground-albedo", "0.2",
                               "--samples", "400", "--seed", "7", "--json"],
        "valid_render.txt": ["--turbidity", "2.5", "--height-m", "120", "--model", "zhao",
                             "--size=64x32", "--north-deg", "-30", "-o", "out.png"],
    }
    for name, args in seeds.items():
        write(t, name, "\n".join(args).encode())


# --- fuzz_tracker: the byte layout fuzz_tracker.cpp decodes -----------------------------------------
def tracker_frame(kind, w, h, fmt=3, proj=2, sun_zenith_deg=40, turbidity=3.0, time=None):
    """kind: bit 0 = a rendered sky; bits 2–4 = the time rule (0: +1/30 s, 2: a raw double)."""
    b = bytes([kind, w - 1, h - 1, fmt, 0, 0, proj, 90, sun_zenith_deg, 64,
               int(round((turbidity - 1.7) * 256 / 20))])
    if time is not None:
        b += struct.pack("<d", time)
    return b


def tracker_seeds():
    t = "fuzz_tracker"
    head = bytes([0, 63, 56, 1])  # cfg, 64 probes, 64 samples, seed
    # the probes of a 64×32 frame read from a smaller later frame
    write(t, "row01_smaller_later_frame.bin", head + tracker_frame(1, 64, 32) +
          tracker_frame(1, 32, 16) + tracker_frame(1, 64, 32))
    # a time step that overflows (−1.7e308 → 1.7e308), then an ordinary frame
    write(t, "row09_time_overflow.bin", head + tracker_frame(1 | (4 << 2), 32, 16) +
          tracker_frame(1 | (2 << 2), 32, 16, time=1.7e308) + tracker_frame(1, 32, 16))
    # a huge process noise
    write(t, "row09_huge_process_noise.bin", bytes([1, 63]) + struct.pack("<d", 1e300) +
          bytes([56, 1]) + tracker_frame(1, 32, 16) + tracker_frame(1, 32, 16, turbidity=8.0))


if __name__ == "__main__":
    image_seeds()
    cli_seeds()
    tracker_seeds()
