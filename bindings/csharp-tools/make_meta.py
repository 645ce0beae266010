#!/usr/bin/env python3
"""Unity .meta files for the UPM package in bindings/csharp, with stable GUIDs.

Every asset Unity imports from a package (every file and folder except hidden ones, names ending
in '~', 'cvs' and '*.tmp', and what lies inside those) needs a NAME.meta next to it holding a GUID
that stays the same across machines and checkouts. This script writes the missing ones with
guid = md5("<package name>/<package-relative path>") (32 hex digits), so a regenerated file gets
the same GUID; existing .meta files are never rewritten (Unity may have added import settings).
The contents of Samples~/<sample>/ get .meta files too (Unity copies them into Assets/ when the
sample is imported, which keeps the sample's GUIDs stable); Samples~ itself and Documentation~ do not.

  make_meta.py [PACKAGE_DIR]           write the missing .meta files
  make_meta.py --check [PACKAGE_DIR]   exit 1 when an asset or folder lacks its .meta, a .meta has
                                       no asset (or belongs to an ignored name), a GUID is malformed
                                       or two .meta files share a GUID
  make_meta.py --prune [PACKAGE_DIR]   also delete orphaned .meta files
"""
import hashlib
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_PACKAGE = os.path.normpath(os.path.join(HERE, "..", "csharp"))
# files that are never assets (besides Unity's ignore rules): native binaries under Plugins are
# not committed, and their metas hold import settings Unity writes
NOT_ASSETS = re.compile(r"\.(so(\.\d+)*|dll|dylib|bundle|a|bc)$")

IMPORTER_TAIL = """  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""
IMPORTERS = {
    ".cs": "MonoImporter:\n  externalObjects: {}\n  serializedVersion: 2\n  defaultReferences: []\n"
           "  executionOrder: 0\n  icon: {instanceID: 0}\n",
    ".asmdef": "AssemblyDefinitionImporter:\n  externalObjects: {}\n",
    ".shader": "ShaderImporter:\n  externalObjects: {}\n  defaultTextures: []\n  nonModifiableTextures: []\n",
    ".hlsl": "ShaderIncludeImporter:\n  externalObjects: {}\n",
    ".cginc": "ShaderIncludeImporter:\n  externalObjects: {}\n",
    ".md": "TextScriptImporter:\n  externalObjects: {}\n",
    ".txt": "TextScriptImporter:\n  externalObjects: {}\n",
    ".json": "TextScriptImporter:\n  externalObjects: {}\n",
}
FOLDER = "folderAsset: yes\nDefaultImporter:\n  externalObjects: {}\n"
DEFAULT = "DefaultImporter:\n  externalObjects: {}\n"


def ignored(name):
    """Unity's rule for names it does not import."""
    return name.startswith(".") or name.endswith("~") or name.lower() == "cvs" or name.endswith(".tmp")


def assets(root):
    """(relative path, is_dir) of every asset that needs a .meta."""
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        parts = [] if rel_dir == "." else rel_dir.split(os.sep)
        # inside Samples~/<sample>/: assets (copied into Assets/); Samples~ itself is not
        in_sample = len(parts) >= 2 and parts[0] == "Samples~"
        walkable = []
        for d in sorted(dirnames):
            if parts == [] and d == "Samples~":
                walkable.append(d)
                continue
            if len(parts) == 1 and parts[0] == "Samples~" and not ignored(d):
                walkable.append(d)  # the sample folder: walked, no .meta (its contents are copied)
                continue
            if ignored(d) or (parts and parts[0] != "Samples~" and any(ignored(p) for p in parts)):
                continue
            walkable.append(d)
            out.append((os.path.join(rel_dir, d) if parts else d, True))
        dirnames[:] = walkable
        if parts and parts[0] == "Samples~" and not in_sample:
            continue
        if parts and any(ignored(p) for p in parts) and not in_sample:
            continue
        for f in sorted(filenames):
            if ignored(f) or f.endswith(".meta") or NOT_ASSETS.search(f):
                continue
            out.append((os.path.join(rel_dir, f) if parts else f, False))
    return out


def package_name(root):
    with open(os.path.join(root, "package.json"), encoding="utf-8") as fh:
        return json.load(fh)["name"]


def guid_of(name, rel):
    return hashlib.md5((name + "/" + rel.replace(os.sep, "/")).encode("utf-8")).hexdigest()


def meta_text(guid, rel, is_dir):
    if is_dir:
        body = FOLDER
    elif os.path.basename(rel) == "package.json" and os.sep not in rel:
        body = "PackageManifestImporter:\n  externalObjects: {}\n"
    else:
        body = IMPORTERS.get(os.path.splitext(rel)[1].lower(), DEFAULT)
    return "fileFormatVersion: 2\nguid: %s\n%s%s" % (guid, body, IMPORTER_TAIL)


def main(argv):
    mode = "write"
    args = []
    for a in argv:
        if a in ("--check", "--prune"):
            mode = a[2:]
        else:
            args.append(a)
    root = os.path.abspath(args[0] if args else DEFAULT_PACKAGE)
    name = package_name(root)
    wanted = assets(root)
    wanted_metas = {rel + ".meta" for rel, _ in wanted}
    problems = []
    written = 0
    for rel, is_dir in wanted:
        meta = os.path.join(root, rel + ".meta")
        if os.path.exists(meta):
            continue
        if mode == "check":
            problems.append("missing .meta: %s%s" % (rel, "/" if is_dir else ""))
        else:
            with open(meta, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(meta_text(guid_of(name, rel), rel, is_dir))
            written += 1
    # every .meta in the tree: orphans, malformed and duplicate GUIDs
    seen = {}
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames.sort()
        for f in sorted(filenames):
            if not f.endswith(".meta"):
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), root)
            if rel not in wanted_metas:
                base = os.path.join(dirpath, f[:-5])
                if NOT_ASSETS.search(f[:-5]) and os.path.exists(base):
                    continue  # a native plug-in's import settings (not committed)
                if mode == "prune":
                    os.remove(os.path.join(dirpath, f))
                    print("removed orphaned", rel)
                else:
                    problems.append(".meta without an asset (or for a name Unity ignores): " + rel)
                continue
            with open(os.path.join(dirpath, f), encoding="utf-8") as fh:
                text = fh.read()
            m = re.search(r"^guid: ([0-9a-f]+)\s*$", text, re.M)
            if not m or len(m.group(1)) != 32:
                problems.append("no 32-hex-digit guid in " + rel)
                continue
            if not text.startswith("fileFormatVersion: 2\n"):
                problems.append("not a fileFormatVersion 2 .meta: " + rel)
            seen.setdefault(m.group(1), []).append(rel)
    for guid, rels in sorted(seen.items()):
        if len(rels) > 1:
            problems.append("GUID %s shared by %s" % (guid, ", ".join(rels)))
    for p in problems:
        print("FAIL", p)
    if mode == "check":
        if not problems:
            print("ok   %d assets and folders of %s have a .meta; %d GUIDs, all distinct"
                  % (len(wanted), name, len(seen)))
        return 1 if problems else 0
    print("wrote %d .meta files (%d assets)" % (written, len(wanted)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
