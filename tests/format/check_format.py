#!/usr/bin/python3
"""Fails when a C++ source of the tree differs from what clang-format makes of
it with the repository's own .clang-format; names every such file and the
first lines that differ. With --selftest, checks that a badly formatted file
is caught (so the check cannot pass by reading nothing).

  check_format.py SOURCE_ROOT CLANG_FORMAT [--selftest]
"""
import difflib
import pathlib
import subprocess
import sys
import tempfile

FOLDERS = ["app", "core", "cube", "particles", "io", "tests"]


def formatted(clang_format, path, style_root):
    # --assume-filename picks the .clang-format of style_root for text on stdin.
    text = path.read_text()
    out = subprocess.run([clang_format, "--style=file", "--assume-filename=" + str(style_root / path.name)],
                         input=text, capture_output=True, text=True, check=True)
    return text, out.stdout


def check(root, clang_format, files):
    bad = []
    for path in files:
        text, want = formatted(clang_format, path, root)
        if text != want:
            diff = list(difflib.unified_diff(text.splitlines(), want.splitlines(), lineterm="", n=0))
            bad.append((path, diff[2:8]))
    return bad


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    clang_format = sys.argv[2]
    if "--selftest" in sys.argv[3:]:
        with tempfile.TemporaryDirectory() as tmp:
            probe = pathlib.Path(tmp) / "Probe.cpp"
            probe.write_text("int  f( int a ){return a;}\n")
            if not check(root, clang_format, [probe]):
                sys.exit("selftest: a badly formatted file was not caught")
        print("format selftest: a badly formatted file is caught")
        return
    files = sorted(p for folder in FOLDERS for ext in ("*.cpp", "*.hpp") for p in (root / folder).rglob(ext))
    if not files:
        sys.exit("no C++ sources found under " + str(root))
    bad = check(root, clang_format, files)
    for path, diff in bad:
        print(f"{path.relative_to(root)}: differs from clang-format")
        for line in diff:
            print("    " + line)
    if bad:
        sys.exit(f"{len(bad)} of {len(files)} files differ from .clang-format "
                 f"(run: clang-format -i <files>, clang-format {sys.argv[2]})")
    print(f"format: {len(files)} files follow .clang-format")


if __name__ == "__main__":
    main()
