#!/usr/bin/env python3
"""Times the fast render kernels of an older revision against the working tree's in one process,
call by call (bench/kernel_ab.cpp), and checks that they give the same bytes.

Why: on a shared machine the speed drifts by up to 2x within minutes, so two benchmark runs of
two binaries (bench/render_ab.py) cannot resolve a change of a few per cent. Here every repetition
runs both kernels back to back on the same frame, alternating which goes first, and the ratio is
the median of the per-pair ratios. The frame is small by default (1920x64: in cache), so the
kernel's own cost is timed, not the machine's spare memory bandwidth; --full times 1920x1080 and
--size WxH any frame (3840x2160: outputs past the streaming-store threshold).

How: the kernel files of REV (core/render/fast_kernels*.{inc,cpp,hpp}, depth_scan.inc) are
written to a scratch directory that shadows the tree's (-iquote), and fast_kernels_<isa>.cpp is
compiled twice, old and new, with its namespace renamed and the build's own command for that
file (BUILD/compile_commands.json); both link against BUILD's libaerial_core.a, whose plan,
block and tables they share. So REV must differ from the working
tree in those kernel files only: anything else under core/ that differs is refused, unless it
differs in comments and blank space only (the compiler's own comment stripping, `-fpreprocessed
-E`, then the tokens compared), which cannot change what the two builds share.

Usage: bench/kernel_ab.py REV [--isa avx512|avx2] [--build build] [--repetitions 200]
                              [--full | --size WxH]
                              [--allow-differ] [--check-comment-filter]
Example: bench/kernel_ab.py HEAD            (the uncommitted kernel change against the last commit)
Prints per format and operation the old and new best time (ns per pixel) and the paired median
ratio new/old. Exits 1 when the outputs differ (unless --allow-differ), 77 when this CPU lacks
the instruction set, 2 on a usage or build error.
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
KERNEL_FILE = re.compile(r"^core/render/(fast_kernels[^/]*\.(inc|cpp|hpp)|depth_scan\.inc)$")
FORMATS = ["RGB32F", "RGB8", "RGBA8", "BGR8"]
OPS = ["apply", "remove", "transfer"]
ISAS = ["avx512", "avx2"]


def git(*args):
    return subprocess.run(["git", "-C", ROOT, *args], check=True, capture_output=True,
                          text=True).stdout


def code_tokens(cxx, text):
    """TEXT (a C++ source) without its comments, by the compiler's preprocessor in its
    already-preprocessed mode (comments removed, no include or macro expanded), as its
    whitespace-separated tokens; None where the compiler cannot read it."""
    r = subprocess.run([cxx, "-fpreprocessed", "-E", "-P", "-x", "c++", "-"], input=text,
                       capture_output=True, text=True)
    return r.stdout.split() if r.returncode == 0 else None


def check_comment_filter(cxx):
    """code_tokens' own test (--check-comment-filter): sources that differ in comments and blank
    space only compare equal, and any change of code, one inside a string literal that looks like
    a comment included, does not. Returns the failures."""
    base = "static const char* s = \"a // b /* c */\";\nint f(int x) { return x + 1; }\n"
    same = [base.replace("return", "/* one */ return") + "// trailing\n",
            base.replace("{ ", "{\n  // a comment line\n  ").replace("; }", ";\n}\n\n")]
    differ = [base.replace("x + 1", "x + 2"), base.replace("a // b", "a "),
              base.replace("/* c */", ""), base.replace("int f", "long f")]
    want = code_tokens(cxx, base)
    if want is None:
        return [f"{cxx} cannot strip comments (-fpreprocessed -E)"]
    bad = [f"judged different: {t!r}" for t in same if code_tokens(cxx, t) != want]
    bad += [f"judged a comment-only change: {t!r}" for t in differ if code_tokens(cxx, t) == want]
    return bad


def comment_only(cxx, rev, path):
    """Whether PATH differs between REV and the working tree in comments and blank space only."""
    try:
        old = git("show", f"{rev}:{path}")
        new = open(os.path.join(ROOT, path)).read()
    except (subprocess.CalledProcessError, OSError):
        return False  # added or removed
    a, b = code_tokens(cxx, old), code_tokens(cxx, new)
    return a is not None and a == b


def kernel_flags(build, src):
    """The build's command for SRC (compile_commands.json, which CMakeLists.txt exports): the
    compiler, its flags less the source, the output and the dependency-file options, and the
    directory it runs in."""
    db = os.path.join(build, "compile_commands.json")
    if not os.path.exists(db):
        raise SystemExit(f"kernel_ab.py: no {db} (re-run cmake on {build}: CMakeLists.txt sets "
                         "CMAKE_EXPORT_COMPILE_COMMANDS)")
    target = os.path.realpath(os.path.join(ROOT, src))
    for entry in json.load(open(db)):
        cwd = entry["directory"]
        if os.path.realpath(os.path.join(cwd, entry["file"])) != target:
            continue
        argv = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
        flags, skip = [], False
        for a in argv[1:]:
            if skip:
                skip = False
            elif a in ("-o", "-MT", "-MF", "-MQ"):
                skip = True
            elif a not in ("-c", "-MD", "-MMD") and os.path.realpath(os.path.join(cwd, a)) != target:
                flags.append(a)
        return argv[0], flags, cwd
    raise SystemExit(f"kernel_ab.py: {src} is not in {db}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rev", help="the older revision (git rev), e.g. HEAD")
    ap.add_argument("--isa", choices=ISAS, default="avx512")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--repetitions", type=int, default=200)
    size = ap.add_mutually_exclusive_group()
    size.add_argument("--full", action="store_true", help="1920x1080 instead of 1920x64")
    size.add_argument("--size", metavar="WxH", help="another frame size, e.g. 3840x2160")
    ap.add_argument("--check-comment-filter", action="store_true",
                    help="only test the comment-only comparison of core/ files, then exit")
    ap.add_argument("--allow-differ", action="store_true",
                    help="a change meant to change the output bytes")
    args = ap.parse_args()
    w, h = 1920, 1080 if args.full else 64
    if args.size:
        m = re.fullmatch(r"([1-9][0-9]{0,4})x([1-9][0-9]{0,4})", args.size)
        if not m:
            ap.error(f"--size {args.size}: expected WxH, e.g. 3840x2160")
        w, h = int(m.group(1)), int(m.group(2))
    try:
        in_git = subprocess.run(["git", "-C", ROOT, "rev-parse", "--git-dir"],
                                capture_output=True, text=True).returncode == 0
    except FileNotFoundError:
        in_git = False
    if not in_git:
        print("kernel_ab.py: not a git checkout (the old kernels come from git)", file=sys.stderr)
        return 77
    lib = os.path.join(args.build, "libaerial_core.a")
    if not os.path.exists(lib):
        raise SystemExit(f"kernel_ab.py: {lib} not built (cmake --build {args.build})")
    src = f"core/render/fast_kernels_{args.isa}.cpp"
    cxx, flags, cwd = kernel_flags(args.build, src)  # exactly the library's build of that file
    if args.check_comment_filter:
        failures = check_comment_filter(cxx)
        for f in failures:
            print(f"kernel_ab.py: comment filter: {f}", file=sys.stderr)
        return 1 if failures else 0
    changed = [f for f in git("diff", "--name-only", args.rev, "--", "core").split() if f]
    others = [f for f in changed if not KERNEL_FILE.match(f) and not comment_only(cxx, args.rev, f)]
    if others:
        raise SystemExit(f"kernel_ab.py: {args.rev} differs from the working tree outside the "
                         f"kernel files, in more than comments ({', '.join(others)}); the two "
                         f"builds would not share the library's types")
    with tempfile.TemporaryDirectory() as tmp:
        old = os.path.join(tmp, "old")
        os.makedirs(os.path.join(old, "core", "render"))
        for f in git("ls-tree", "--name-only", args.rev, "core/render/").split():
            if KERNEL_FILE.match(f):
                with open(os.path.join(old, f), "w") as out:
                    out.write(git("show", f"{args.rev}:{f}"))
        jobs = [
            [cxx, *flags, f"-iquote{old}", f"-Dkernels_{args.isa}=kernels_ab_old", "-c",
             os.path.join(old, src), "-o", os.path.join(tmp, "old.o")],
            [cxx, *flags, f"-Dkernels_{args.isa}=kernels_ab_new", "-c", os.path.join(ROOT, src),
             "-o", os.path.join(tmp, "new.o")],
            [cxx, *flags, "-c", os.path.join(HERE, "kernel_ab.cpp"), "-o",
             os.path.join(tmp, "main.o")],
        ]
        procs = [subprocess.Popen(j, stderr=subprocess.PIPE, text=True, cwd=cwd) for j in jobs]
        for j, p in zip(jobs, procs):
            _, err = p.communicate()
            if p.returncode != 0:
                print(err, file=sys.stderr)
                print(f"kernel_ab.py: compile failed: {' '.join(j)}", file=sys.stderr)
                return 2
        exe = os.path.join(tmp, "kernel_ab")
        link = [cxx, "-o", exe, os.path.join(tmp, "main.o"), os.path.join(tmp, "old.o"),
                os.path.join(tmp, "new.o"), lib, "-lopencv_core", "-pthread", "-ldl"]
        if subprocess.run(link).returncode != 0:
            print("kernel_ab.py: link failed", file=sys.stderr)
            return 2
        run = subprocess.run([exe, str(w), str(h), str(args.repetitions), args.isa],
                             capture_output=True, text=True)
        if run.returncode != 0:
            print(run.stderr, end="", file=sys.stderr)
            return run.returncode  # 77: this CPU lacks the instruction set
        out = run.stdout
    print(f"{args.isa} kernels, {w}x{h}, one thread, {args.repetitions} paired repetitions; "
          f"old = {args.rev}, new = working tree")
    print("| format | operation | old ns/px (best) | new ns/px (best) | new / old (paired median) "
          "| bytes |")
    print("|---|---|---|---|---|---|")
    differ = 0
    for line in out.split("\n"):
        if not line:
            continue
        fmt, op, t_old, t_new, ratio, same = line.split()
        differ += same != "same"
        print(f"| {FORMATS[int(fmt)]} | {OPS[int(op)]} | {float(t_old):.3f} | {float(t_new):.3f} "
              f"| {float(ratio):.3f} | {same} |")
    if differ and not args.allow_differ:
        print(f"kernel_ab.py: {differ} cases give different bytes", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
