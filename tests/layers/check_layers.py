#!/usr/bin/python3
"""Fails when a source file includes a header of a layer it may not use.

Each folder is a layer (one CMake library); a layer may include its own
headers and those of the layers it is built on (BELOW, transitively), never a
higher layer or a sibling (core/fluid and core/solid do not see each other).
tests/ and scripts/ are not layers. Prints each offending include with its
file and line. The build enforces the same through per-library include roots;
this check names the offence before the compiler does and also covers
headers no source includes yet.

  check_layers.py SOURCE_ROOT
"""
import pathlib
import re
import sys

# Each layer and the layers directly below it (as linked in CMake).
BELOW = {
    "core/base": [],
    "cube": ["core/base"],
    "particles": ["cube"],
    "core/state": ["particles"],
    "core/poisson": ["core/state"],
    "core/fluid": ["core/poisson"],
    "core/solid": ["core/state"],
    "core": ["core/fluid", "core/solid"],
    "io": ["core"],
    "app": ["io"],
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def usable(layer):
    """The layers `layer` may include: itself and everything below it."""
    seen, todo = {layer}, [layer]
    while todo:
        for lower in BELOW[todo.pop()]:
            if lower not in seen:
                seen.add(lower)
                todo.append(lower)
    return seen


def layer_of(path):
    """The layer of a repository-relative path (its longest matching folder), or None."""
    for name in sorted(BELOW, key=len, reverse=True):
        if path.startswith(name + "/") and "/" not in path[len(name) + 1:]:
            return name
    return None


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = pathlib.Path(sys.argv[1])
    offences, files = [], 0
    for top in ("core", "cube", "particles", "io", "app"):
        for source in sorted((root / top).rglob("*")):
            if source.suffix not in (".hpp", ".cpp", ".h", ".inl"):
                continue
            files += 1
            relative = source.relative_to(root).as_posix()
            mine = layer_of(relative)
            if mine is None:
                offences.append(f"{relative}: is in no layer (a folder the layers do not name)")
                continue
            for number, line in enumerate(source.read_text().splitlines(), 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                target = match.group(1)
                if "/" not in target:  # a bare name: the same folder, hence the same layer
                    continue
                theirs = layer_of(target)
                if theirs is None:
                    offences.append(f"{relative}:{number}: includes '{target}', which is in no layer")
                elif theirs not in usable(mine):
                    offences.append(f"{relative}:{number}: layer {mine} includes '{target}' "
                                    f"of the layer {theirs}, which is not below it")
    for offence in offences:
        print(offence)
    print(f"check_layers: {files} files, {len(offences)} include(s) of a layer not below")
    return 1 if offences or files == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
