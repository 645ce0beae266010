#!/usr/bin/env python3
"""Regenerate the Kider et al. 2014 subset in this folder from the full captures.

The full files (81 directions, columns index, azimuth_deg, zenith_deg, X, Y, Z, L380 ... L780) live in
the shared data folder (`shared/data/kider/`, see README.md here for provenance). This script keeps the
columns index, azimuth_deg, zenith_deg, X, Y, Z (the spectral columns are dropped to keep the
repository small), copies the values as text (no reformatting, so the subset is byte-for-byte
reproducible), and writes `manifest.csv` (file name -> capture time in UTC, ISO 8601; the file names
are local EDT = UTC-4).

Usage: python3 make_subset.py [SOURCE_DIR] [DEST_DIR]
  SOURCE_DIR defaults to <repo>/../shared/data/kider, DEST_DIR to the folder of this script.
"""

import csv
import datetime
import glob
import os
import sys

KEEP = ("index", "azimuth_deg", "zenith_deg", "X", "Y", "Z")
EDT = datetime.timezone(datetime.timedelta(hours=-4))

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DEFAULT_SOURCE = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "data", "kider"))


def utc_of(file_name):
    """'2013-05-27T09-30-00.csv' (local EDT) -> '2013-05-27T13:30:00Z'."""
    stem = os.path.splitext(os.path.basename(file_name))[0]
    local = datetime.datetime.strptime(stem, "%Y-%m-%dT%H-%M-%S").replace(tzinfo=EDT)
    return local.astimezone(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def subset(src, dst):
    with open(src, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = [header.index(name) for name in KEEP]
        rows = [[row[c] for c in cols] for row in reader if row]
    with open(dst, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(KEEP)
        writer.writerows(rows)
    return len(rows)


def main(argv):
    source = os.path.abspath(argv[1]) if len(argv) > 1 else DEFAULT_SOURCE
    dest = os.path.abspath(argv[2]) if len(argv) > 2 else HERE
    files = sorted(glob.glob(os.path.join(source, "2013-05-27T*.csv")))
    if not files:
        sys.exit("no captures found in %s" % source)
    manifest = []
    for src in files:
        name = os.path.basename(src)
        n = subset(src, os.path.join(dest, name))
        if n != 81:
            sys.exit("%s: expected 81 directions, got %d" % (name, n))
        manifest.append((name, utc_of(name)))
    with open(os.path.join(dest, "manifest.csv"), "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(("file", "utc"))
        writer.writerows(manifest)
    print("wrote %d captures and manifest.csv to %s" % (len(files), dest))


if __name__ == "__main__":
    main(sys.argv)
