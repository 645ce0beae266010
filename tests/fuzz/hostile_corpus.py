#!/usr/bin/env python3
"""The hostile-input corpus, run through the CLI (ctest fuzz.hostile_corpus; standard library only).

Each generator below writes the variants of one class of crafted input (images that claim more than
they hold, formats the API does not name, nested or oversized calibration files, files that are not
regular files, over-long lines, truncated data). Every case runs `aerial` in a child process and
must end within CASE_SECONDS with a peak RSS of at most CASE_RSS_BYTES, a non-zero exit status and a
message on stderr that names the argument (each stderr line comes from the CLI itself: nothing from
libpng, libjpeg or a sanitizer). Checks of the rows whose input is valid but was read wrongly (a
depth EXR read from A, a long CSV line split in two) compare the CLI's output with the right answer.

    python3 tests/fuzz/hostile_corpus.py --cli build/bin/aerial [--sanitize address] [-k NAME]

The byte builders (webp(), jpeg_sof(), exr_channels(), ...) are also used by make_corpus.py for the
fuzz_image_load seeds.
"""
import argparse
import json
import os
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib

# The bounds of every case: 5 s wall clock and 1 GB peak RSS (ASan's shadow memory included).
CASE_SECONDS = 5.0
CASE_RSS_BYTES = 10 ** 9
# A message names the argument and quotes at most a bounded excerpt of any input: the CLI's whole
# stderr for one refused input stays under this (a 100 kB input echoed whole would not).
MAX_STDERR_BYTES = 2048

SUN = ["--sun-zenith-deg", "40", "--sun-azimuth-deg", "135"]


# ---- byte builders -------------------------------------------------------------------------------
def png_chunk(kind, data, crc=None):
    c = zlib.crc32(kind + data) if crc is None else crc
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", c)


def png_rgb(w, h, value=128):
    raw = b"".join(b"\0" + bytes([value]) * (3 * w) for _ in range(h))
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


def png_bad_ancillary_crc(w=8, h=8):
    """A valid PNG with a tEXt chunk whose CRC is wrong (libpng warns and would go on)."""
    p = png_rgb(w, h)
    at = 8 + 25  # after the signature and IHDR
    return p[:at] + png_chunk(b"tEXt", b"Comment\0hello", crc=0x12345678) + p[at:]


def webp_lossless(w=16383, h=16383):
    """A WebP (VP8L) header claiming w×h, a few bytes of data."""
    bits = (w - 1) | ((h - 1) << 14)
    vp8l = b"\x2f" + struct.pack("<I", bits) + b"\x00" * 5
    body = b"WEBP" + b"VP8L" + struct.pack("<I", len(vp8l)) + vp8l
    return b"RIFF" + struct.pack("<I", len(body)) + body


def bmp(w=20000, h=20000):
    return (b"BM" + struct.pack("<IHHI", 54, 0, 0, 54) +
            struct.pack("<IiiHHIIiiII", 40, w, h, 1, 24, 0, 0, 2835, 2835, 0, 0) + b"\0" * 16)


def tiff(w=20000, h=20000):
    entries = [(256, 4, 1, w), (257, 4, 1, h), (258, 3, 1, 8), (259, 3, 1, 1), (262, 3, 1, 1)]
    ifd = struct.pack("<H", len(entries)) + b"".join(
        struct.pack("<HHII", t, ty, n, v) for t, ty, n, v in entries) + b"\0\0\0\0"
    return b"II*\0" + struct.pack("<I", 8) + ifd


def jp2():
    return b"\0\0\0\x0cjP  \r\n\x87\n" + b"\0\0\0\x14ftypjp2 \0\0\0\0jp2 " + b"\0" * 32


def gif(w=20000, h=20000):
    return b"GIF89a" + struct.pack("<HH", w, h) + b"\0\0\0" + b"\x3b"


def jpeg_sof(w, h, sof=0xC0, after_app0=b""):
    """SOI, APP0 (JFIF), optional stray bytes, an SOFn claiming w×h, DHT-less SOS, a few bytes, EOI:
    the header is enough for a size check; the data is not a real scan."""
    s = b"\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00" + after_app0
    s += bytes([0xFF, sof]) + b"\x00\x11\x08" + struct.pack(">HH", h, w)
    s += b"\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01"
    s += b"\xFF\xDA\x00\x0C\x03\x01\x00\x02\x11\x03\x11\x00\x3F\x00"
    return s + b"\x12\x34\x56\x78" * 16 + b"\xFF\xD9"


def jpeg_markers(data):
    """(offset, marker, length) of each segment before the scan of a real JPEG."""
    out, i = [], 2
    while i + 4 <= len(data) and data[i] == 0xFF:
        m = data[i + 1]
        n = struct.unpack(">H", data[i + 2:i + 4])[0]
        out.append((i, m, n))
        if m == 0xDA:
            break
        i += 2 + n
    return out


def jpeg_resized(real, w, h, after_app0=b""):
    """A real JPEG whose SOF0 is set to w×h, optionally with stray bytes inserted after APP0."""
    b = bytearray(real)
    for off, m, _ in jpeg_markers(real):
        if m in (0xC0, 0xC1, 0xC2):
            b[off + 5:off + 9] = struct.pack(">HH", h, w)
    for off, m, n in jpeg_markers(real):
        if m == 0xE0:
            at = off + 2 + n
            return bytes(b[:at]) + after_app0 + bytes(b[at:])
    return bytes(b)


def exr_attr(name, kind, value):
    return name + b"\0" + kind + b"\0" + struct.pack("<i", len(value)) + value


def exr_channels(w, h, channels):
    """An uncompressed scanline EXR of FLOAT channels {name: value}, each a constant."""
    names = sorted(channels)
    ch = b"".join(n.encode() + b"\0" + struct.pack("<i", 2) + b"\0\0\0\0" + struct.pack("<ii", 1, 1)
                  for n in names) + b"\0"
    box = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    head = b"\x76\x2f\x31\x01\x02\x00\x00\x00"
    head += exr_attr(b"channels", b"chlist", ch)
    head += exr_attr(b"compression", b"compression", b"\x00")
    head += exr_attr(b"dataWindow", b"box2i", box)
    head += exr_attr(b"displayWindow", b"box2i", box)
    head += exr_attr(b"lineOrder", b"lineOrder", b"\0")
    head += exr_attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1.0))
    head += exr_attr(b"screenWindowCenter", b"v2f", b"\0" * 8)
    head += exr_attr(b"screenWindowWidth", b"float", struct.pack("<f", 1.0))
    head += b"\0"
    line = 4 * w * len(names)
    first = len(head) + 8 * h
    table = b"".join(struct.pack("<Q", first + y * (8 + line)) for y in range(h))
    row = b"".join(struct.pack("<f", channels[n]) * w for n in names)
    return head + table + b"".join(struct.pack("<ii", y, line) + row for y in range(h))


def exr_two_parts(w, h, h2):
    """A multi-part EXR: part 0 is w×h, part 1's data window claims w×h2 lines (its offset table
    alone would be 8·h2 bytes)."""
    def part_header(name, hh):
        ch = b"Y\0" + struct.pack("<i", 2) + b"\0\0\0\0" + struct.pack("<ii", 1, 1) + b"\0"
        box = struct.pack("<iiii", 0, 0, w - 1, hh - 1)
        display = struct.pack("<iiii", 0, 0, w - 1, h - 1)  # one display window for all parts
        return (exr_attr(b"channels", b"chlist", ch) +
                exr_attr(b"compression", b"compression", b"\x00") +
                exr_attr(b"dataWindow", b"box2i", box) +
                exr_attr(b"displayWindow", b"box2i", display) +
                exr_attr(b"lineOrder", b"lineOrder", b"\0") +
                exr_attr(b"name", b"string", name) +
                exr_attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1.0)) +
                exr_attr(b"screenWindowCenter", b"v2f", b"\0" * 8) +
                exr_attr(b"screenWindowWidth", b"float", struct.pack("<f", 1.0)) +
                exr_attr(b"type", b"string", b"scanlineimage") + b"\0")
    head = b"\x76\x2f\x31\x01\x02\x10\x00\x00" + part_header(b"a", h) + part_header(b"b", h2)
    return head + b"\0" + struct.pack("<Q", 0) * (h + 64)


def riff_chunk(fcc, data):
    return fcc + struct.pack("<I", len(data)) + data + (b"\0" if len(data) % 2 else b"")


def riff_list(kind, data):
    return b"LIST" + struct.pack("<I", len(data) + 4) + kind + data


def avi_mjpg(frames, w, h):
    """An MJPG AVI (avih, one video stream, movi, idx1) of the given JPEG frames, declared w×h."""
    n = len(frames)
    avih = struct.pack("<14I", 100000, 0, 0, 0x10, n, 0, 1, 1 << 20, w, h, 0, 0, 0, 0)
    strh = (b"vidsMJPG" + struct.pack("<IHHIIIIIIiI", 0, 0, 0, 0, 1, 10, 0, n, 1 << 20, -1, 0) +
            struct.pack("<4H", 0, 0, min(w, 65535), min(h, 65535)))
    strf = struct.pack("<IiiHH4sIiiII", 40, w, h, 1, 24, b"MJPG", 0, 0, 0, 0, 0)
    hdrl = riff_list(b"hdrl", riff_chunk(b"avih", avih) +
                     riff_list(b"strl", riff_chunk(b"strh", strh) + riff_chunk(b"strf", strf)))
    movi, idx, off = b"", b"", 4
    for f in frames:
        c = riff_chunk(b"00dc", f)
        idx += b"00dc" + struct.pack("<III", 0x10, off, len(f))
        movi += c
        off += len(c)
    body = b"AVI " + hdrl + riff_list(b"movi", movi) + riff_chunk(b"idx1", idx)
    return b"RIFF" + struct.pack("<I", len(body)) + body


def samples_csv(rows=59, pad_row=None, pad_to=0):
    """zenith_deg,azimuth_deg,luminance of a smooth sky; row pad_row padded with a comment."""
    lines = ["zenith_deg,azimuth_deg,luminance"]
    for i in range(rows):
        z, a = 5 + (i * 37) % 80, (i * 61) % 360
        lines.append("%g,%g,%.6g" % (z, a, 1.0 + 0.02 * z + 0.5 / (1 + abs(a - 135) / 20)))
        if i == pad_row:
            lines[-1] += " #" + "x" * max(0, pad_to - len(lines[-1]) - 2)
    return ("\n".join(lines) + "\n").encode()


# ---- the corpus ----------------------------------------------------------------------------------
class Corpus:
    def __init__(self, cli, work):
        self.cli, self.work = cli, work
        self.cases = []   # (name, argv, stderr regex): refused inputs
        self.checks = []  # (name, function): rows whose right answer is checked

    def path(self, name):
        return os.path.join(self.work, name)

    def file(self, name, data):
        with open(self.path(name), "wb") as f:
            f.write(data)
        return self.path(name)

    def sparse(self, name, size):
        with open(self.path(name), "wb") as f:
            f.truncate(size)
        return self.path(name)

    def fifo(self, name):
        os.mkfifo(self.path(name), 0o600)
        return self.path(name)

    def link(self, name, target):
        os.symlink(target, self.path(name))
        return self.path(name)

    def refused(self, name, argv, message):
        self.cases.append((name, argv, message))


def image_args(path):
    return ["estimate", path] + SUN


def build(c):
    # Real frames the crafted ones start from, rendered by the CLI itself.
    sky_jpg, sky_png = c.path("sky.jpg"), c.path("sky.png")
    for out in (sky_jpg, sky_png):
        subprocess.run([c.cli, "sky", "--turbidity", "3"] + SUN + ["--size", "160", "-o", out],
                       check=True, stdout=subprocess.DEVNULL)
    real_jpg = open(sky_jpg, "rb").read()

    # Row 1: a JPEG's size is what libjpeg's header read says; stray bytes cannot hide the SOF.
    for label, w, h, extra in [("sof_30000", 30000, 30000, b""),
                               ("sof_30000_stray_007f", 30000, 30000, b"\x00\x7f"),
                               ("sof_30000_stray_ff00", 30000, 30000, b"\xff\x00\x7f\xff"),
                               ("sof_65500x2100", 65500, 2100, b""),
                               ("sof_16384_fill_ff", 16384, 16384, b"\xff\xff\xff")]:
        f = c.file("row01_%s.jpg" % label, jpeg_resized(real_jpg, w, h, extra))
        c.refused("row01_real_jpeg_" + label, image_args(f), r"row01_.*\.jpg")
    # Under the pixel limit: a real 160² JPEG made progressive (SOF2, a DC-only first scan) that
    # claims 11500²: its scan data ends long before the image does.
    prog = bytearray(jpeg_resized(real_jpg, 11500, 11500).replace(b"\xff\xc0", b"\xff\xc2", 1))
    for off, m, _ in jpeg_markers(bytes(prog)):
        if m == 0xDA:
            prog[off + 4 + 1 + 2 * prog[off + 4] + 1] = 0  # Se = 0
    f = c.file("row01_progressive_11500.jpg", bytes(prog))
    c.refused("row01_progressive_11500_under_the_limit", image_args(f),
              r"row01_progressive_11500\.jpg.*JPEG")
    for sof in (0xC0, 0xC1, 0xC2):
        for extra in (b"", b"\x00\x7f"):
            name = "row01_synthetic_sof%x_%s.jpg" % (sof, "stray" if extra else "plain")
            f = c.file(name, jpeg_sof(30000, 30000, sof, extra))
            c.refused(name[:-4], image_args(f), re.escape(name))

    # Row 2: only PNG, JPEG (by signature) and EXR (by magic): other formats are named and refused.
    foreign = {"webp": webp_lossless(), "bmp": bmp(), "tiff": tiff(), "jp2": jp2(), "gif": gif(),
               "jp2_codestream": b"\xff\x4f\xff\x51" + b"\0" * 60}
    names = {"webp": "WebP", "bmp": "BMP", "tiff": "TIFF", "jp2": "JPEG 2000", "gif": "GIF",
             "jp2_codestream": "JPEG 2000"}
    for kind, data in foreign.items():
        for ext in ("png", "jpg", "exr"):
            f = c.file("row02_%s.%s" % (kind, ext), data)
            expect = (r"row02_%s\.%s.*(signature says %s|not a readable EXR)" %
                      (kind, ext, re.escape(names[kind])))
            c.refused("row02_%s_named_%s" % (kind, ext), image_args(f), expect)

    # EXR: only single-part images; a second part's header cannot claim what the first does not.
    f = c.file("row02_exr_two_parts.exr", exr_two_parts(4, 3, 1 << 28))
    c.refused("row02_exr_multipart_second_part_2e28_lines", image_args(f),
              r"row02_exr_two_parts\.exr.*multi-part")

    # Row 3: calibration files, capped in size and nesting before any parser sees them.
    calib = ["estimate", sky_png] + SUN + ["--projection", "kannala-brandt", "--calib"]
    deep = {
        "yaml_brackets.yaml": b"%YAML:1.0\nK: " + b"[" * 100000 + b"\n",
        "yaml_braces.yaml": b"%YAML:1.0\nK: " + b"{a: " * 50000 + b"\n",
        "json_braces.json": b'{"K": ' + b'{"a": ' * 50000 + b"\n",
        "json_brackets.json": b'{"K": ' + b"[" * 100000,
        "yaml_block_indent.yaml": b"%YAML:1.0\nK:\n" +
        b"".join(b" " * i + b"a:\n" for i in range(1, 400)),
        "yaml_dash_sequence.yaml": b"%YAML:1.0\nK:\n" + b"- " * 50000 + b"1\n",
        "xml_elements.xml": b'<?xml version="1.0"?>\n<opencv_storage>\n' + b"<a>" * 100000,
        "yaml_closers_in_comment.yaml": b"%YAML:1.0\n# " + b"]" * 100000 + b"\nK: " +
        b"[" * 100000 + b"\n",
        "json_closers_in_string.json": b'{"c": "' + b"}" * 100000 + b'", "K": ' + b"[" * 100000,
        "xml_closers_ahead.xml": b'<?xml version="1.0"?>\n<opencv_storage>\n' + b"</a>" * 50000 +
        b"<a>" * 50000,
    }
    for name, data in deep.items():
        c.refused("row03_deep_" + name.split(".")[0], calib + [c.file("row03_" + name, data)],
                  r"row03_%s.*(nested deeper|indented more)" % re.escape(name))
    big_matrix = (b"%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 100000\n   cols: 100000\n"
                  b"   dt: d\n   data: [ 1 ]\nD: [0, 0, 0, 0]\n")
    c.refused("row03_matrix_declares_1e10_values",
              calib + [c.file("row03_big_matrix.yaml", big_matrix)], r"rows = 100000")
    c.refused("row03_calibration_2MiB", calib + [c.sparse("row03_2MiB.yaml", 2 << 20)],
              r"row03_2MiB\.yaml.*limit")
    c.refused("row03_calibration_dev_zero", calib + [c.link("row03_zero.yaml", "/dev/zero")],
              r"row03_zero\.yaml.*not a regular file")
    c.refused("row03_calibration_fifo", calib + [c.fifo("row03_fifo.yaml")],
              r"row03_fifo\.yaml.*not a regular file")

    # Row 6: a truncated JPEG with FF D9 appended is refused (libjpeg's warnings are errors).
    for pct in (10, 38, 60, 90):
        cut = real_jpg[:len(real_jpg) * pct // 100] + b"\xff\xd9"
        f = c.file("row06_cut_%d.jpg" % pct, cut)
        c.refused("row06_truncated_%d_percent_with_eoi" % pct, image_args(f),
                  r"row06_cut_%d\.jpg.*JPEG" % pct)

    # Row 7: a depth EXR with no channel that names the depth is refused as ambiguous.
    apply = ["apply", sky_png, "--turbidity", "3", "--airlight", "0.8,0.85,0.9", "-o",
             c.path("out.png"), "--depth"]
    for label, chans in [("a_and_depth", {"A": 1.0, "depth": 1e4}),
                         ("only_a", {"A": 1.0}),
                         ("u_v", {"u": 1.0, "v": 2.0})]:
        f = c.file("row07_%s.exr" % label, exr_channels(160, 160, chans))
        c.refused("row07_depth_channels_" + label, apply + [f], r"row07_%s\.exr.*channels" % label)

    # Row 8: the samples CSV: a line longer than the reader's buffer is an error naming the line.
    samples = ["estimate-samples"]
    f = c.file("row08_long_line.csv", samples_csv(59, pad_row=20, pad_to=5000))
    c.refused("row08_samples_line_5000_bytes", samples + [f] + SUN,
              r"row08_long_line\.csv:22: line longer than")
    nul = samples_csv(59).replace(b"\n", b"\0garbage,1,2\n", 5)
    c.refused("row08_samples_nul_byte", samples + [c.file("row08_nul.csv", nul)] + SUN,
              r"row08_nul\.csv:\d+: the line holds a NUL byte")
    c.refused("row08_samples_dev_zero", samples + [c.link("row08_zero.csv", "/dev/zero")] + SUN,
              r"row08_zero\.csv: not a regular file")
    c.refused("row08_samples_fifo", samples + [c.fifo("row08_fifo.csv")] + SUN,
              r"row08_fifo\.csv: not a regular file")
    c.refused("row08_samples_300MiB", samples + [c.sparse("row08_big.csv", 300 << 20)] + SUN,
              r"row08_big\.csv: .*limit")

    # Row 13: every input is a regular file with a size cap (camera CSV, images, videos).
    atten = ["attenuation", "--turbidity", "2", "--distance-m", "1000", "--camera-csv"]
    c.refused("row13_camera_csv_dev_zero", atten + [c.link("row13_zero.csv", "/dev/zero")],
              r"row13_zero\.csv.*not a regular file")
    c.refused("row13_camera_csv_fifo", atten + [c.fifo("row13_fifo.csv")],
              r"row13_fifo\.csv.*not a regular file \(a FIFO\)")
    os.mkdir(c.path("row13_dir.csv"))
    c.refused("row13_camera_csv_directory", atten + [c.path("row13_dir.csv")],
              r"row13_dir\.csv.*not a regular file \(a directory\)")
    c.refused("row13_camera_csv_2MiB", atten + [c.sparse("row13_big.csv", 2 << 20)],
              r"row13_big\.csv.*limit")
    for ext in ("png", "jpg", "exr"):
        c.refused("row13_image_dev_zero_" + ext,
                  image_args(c.link("row13_zero." + ext, "/dev/zero")),
                  r"row13_zero\.%s.*not a regular file" % ext)
        c.refused("row13_image_fifo_" + ext, image_args(c.fifo("row13_fifo." + ext)),
                  r"row13_fifo\.%s.*not a regular file" % ext)
    c.refused("row13_image_5GiB_png", image_args(c.sparse("row13_big.png", 5 << 30)),
              r"row13_big\.png.*limit")
    c.refused("row13_depth_dev_zero", apply + [c.link("row13_depth_zero.exr", "/dev/zero")],
              r"row13_depth_zero\.exr.*not a regular file")
    track = ["track"]
    c.refused("row13_video_dev_zero", track + [c.link("row13_zero.avi", "/dev/zero")] + SUN,
              r"row13_zero\.avi.*not a regular file")
    big = jpeg_resized(real_jpg, 16000, 16000)
    f = c.file("row13_video_16000.avi", avi_mjpg([big, big], 16000, 16000))
    c.refused("row13_video_mjpg_frames_claim_16000", track + [f] + SUN,
              r"row13_video_16000\.avi")
    c.refused("row13_video_fifo", track + [c.fifo("row13_fifo.avi")] + SUN,
              r"row13_fifo\.avi.*not a regular file")

    # Row 15: decoders print nothing of their own, and no message echoes a 100 kB input.
    c.refused("row15_png_bad_ancillary_crc", image_args(c.file("row15_crc.png",
                                                               png_bad_ancillary_crc())),
              r"row15_crc\.png.*CRC")
    stray = real_jpg[:2] + b"\xff\xe0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00"
    body = real_jpg[2:]
    c.refused("row15_jpeg_extraneous_bytes",
              image_args(c.file("row15_extraneous.jpg", stray + b"\x00\x00" + body)),
              r"row15_extraneous\.jpg.*JPEG")
    long_value = "x" * 100000
    c.refused("row15_100kB_flag_value", ["estimate", sky_png, "--sun-zenith-deg", long_value,
                                         "--sun-azimuth-deg", "135"], r"longer than 4096 bytes")
    c.refused("row15_100kB_number", ["estimate", sky_png, "--sun-zenith-deg", "1" + "x" * 3000,
                                     "--sun-azimuth-deg", "135"], r"--sun-zenith-deg '1x+")
    c.refused("row15_4000_byte_path", image_args("/" + "p" * 3990 + ".png"),
              r"\(3995 bytes\)")
    header = b"wavelength_nm," + b"r" * 100000 + b",g,b\n380,1,1,1\n780,1,1,1\n"
    c.refused("row15_100kB_csv_header", atten + [c.file("row15_header.csv", header)],
              r"header column 2")
    field = b"wavelength_nm,r,g,b\n380," + b"9" * 100000 + b"x,1,1\n780,1,1,1\n"
    c.refused("row15_100kB_csv_field", atten + [c.file("row15_field.csv", field)],
              r"\(100001 bytes\)' is not a number")
    c.refused("row15_100kB_camera_name", ["attenuation", "--turbidity", "2", "--distance-m",
                                          "1000", "--camera", "c" * 3000], r"camera 'c+")

    # Checks of rows whose input is valid: the right answer, not a refusal.
    def depth_from_z():
        z_only = c.file("row07_z.exr", exr_channels(160, 160, {"Z": 1e4}))
        a_and_z = c.file("row07_a_z.exr", exr_channels(160, 160, {"A": 1.0, "Z": 1e4}))
        outs = []
        for depth in (z_only, a_and_z):
            out = depth + ".png"
            r = run_case(c.cli, apply[:-3] + ["-o", out, "--depth", depth])
            if r["rc"] != 0:
                return "apply --depth %s: rc %d: %s" % (depth, r["rc"], r["stderr"])
            outs.append(open(out, "rb").read())
        if outs[0] != outs[1]:
            return "a depth EXR with channels A and Z is not read from Z"
        return None

    def long_line_one_sample():
        padded = c.file("row08_padded.csv", samples_csv(59, pad_row=20, pad_to=2000))
        r = run_case(c.cli, ["estimate-samples", padded] + SUN + ["--json"])
        if r["rc"] != 0:
            return "rc %d: %s" % (r["rc"], r["stderr"])
        used = json.loads(r["stdout"])["runs"][0]
        n = used.get("samples_used", used.get("samples"))
        if n != 59:
            return "59 rows (one of them 2000 bytes long) read as %r samples" % n
        return None

    c.checks.append(("row07_depth_exr_a_and_z_read_from_z", depth_from_z))
    c.checks.append(("row08_samples_2000_byte_line_is_one_row", long_line_one_sample))


# ---- running -------------------------------------------------------------------------------------
CHILD_ADDRESS_SPACE_BYTES = None  # RLIMIT_AS of each case's process (not with ASan)


def limit_child():
    if CHILD_ADDRESS_SPACE_BYTES:
        resource.setrlimit(resource.RLIMIT_AS, (CHILD_ADDRESS_SPACE_BYTES,) * 2)


def run_case(cli, args):
    """Runs cli with args: rc, stdout, stderr, seconds and peak RSS (bytes) of the child."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.monotonic()
        p = subprocess.Popen([cli] + args, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                             start_new_session=True, preexec_fn=limit_child)
        killed = []

        def kill():
            killed.append(True)
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        timer = threading.Timer(CASE_SECONDS * 2, kill)
        timer.start()
        _, status, usage = os.wait4(p.pid, 0)
        timer.cancel()
        p.returncode = os.waitstatus_to_exitcode(status)
        seconds = time.monotonic() - t0
        out.seek(0)
        err.seek(0)
        return {"rc": p.returncode, "stdout": out.read().decode("utf-8", "replace"),
                "stderr": err.read().decode("utf-8", "replace"), "seconds": seconds,
                "rss": usage.ru_maxrss * 1024, "killed": bool(killed)}


def judge(name, r, message):
    problems = []
    if r["killed"] or r["seconds"] > CASE_SECONDS:
        problems.append("took %.1f s (limit %.0f s)" % (r["seconds"], CASE_SECONDS))
    if r["rss"] > CASE_RSS_BYTES:
        problems.append("peak RSS %.0f MB (limit %.0f MB)" % (r["rss"] / 1e6, CASE_RSS_BYTES / 1e6))
    if r["rc"] == 0:
        problems.append("exit status 0")
    elif r["rc"] < 0:
        problems.append("killed by signal %d" % -r["rc"])
    err = r["stderr"]
    if len(err.encode()) > MAX_STDERR_BYTES:
        problems.append("stderr is %d bytes (an input echoed whole?)" % len(err.encode()))
    lines = [l for l in err.splitlines() if l.strip()]
    if not lines:
        problems.append("no message on stderr")
    foreign = [l for l in lines if not l.startswith("aerial ")]
    if foreign:
        problems.append("stderr lines not from the CLI: %r" % foreign[:3])
    if lines and not re.search(message, err, re.S):
        problems.append("message does not match /%s/: %r" % (message, err[:300]))
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", required=True)
    ap.add_argument("--sanitize", default="", help="the build's AERIAL_SANITIZE")
    ap.add_argument("-k", default="", help="only the cases whose name contains this")
    a = ap.parse_args()
    if "address" in a.sanitize:
        # ASan stops a child that grows far past the bound (the RSS check still reports it).
        os.environ["ASAN_OPTIONS"] = (os.environ.get("ASAN_OPTIONS", "") +
                                      ":hard_rss_limit_mb=%d" % (3 * CASE_RSS_BYTES // 2 ** 20))
    else:
        # Without a sanitizer an address-space limit keeps a runaway child off the machine's
        # memory; it fails with a message that the case's pattern does not match.
        global CHILD_ADDRESS_SPACE_BYTES
        CHILD_ADDRESS_SPACE_BYTES = 3 << 30
    work = tempfile.mkdtemp(prefix="aerial-hostile-")
    try:
        c = Corpus(os.path.abspath(a.cli), work)
        build(c)
        failed = 0
        ran = 0
        for name, args, message in c.cases:
            if a.k not in name:
                continue
            ran += 1
            r = run_case(c.cli, args)
            problems = judge(name, r, message)
            status = "FAIL" if problems else "ok  "
            print("%s %-44s rc %d  %5.2f s  %6.1f MB" % (status, name, r["rc"], r["seconds"],
                                                         r["rss"] / 1e6))
            for p in problems:
                print("       " + p)
            failed += bool(problems)
        for name, check in c.checks:
            if a.k not in name:
                continue
            ran += 1
            problem = check()
            print("%s %s" % ("FAIL" if problem else "ok  ", name))
            if problem:
                print("       " + problem)
            failed += bool(problem)
        print("%d of %d cases failed" % (failed, ran))
        return 1 if failed else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
