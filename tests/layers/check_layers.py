#!/usr/bin/python3
"""Fails when a source file of a lower layer includes a header of a higher one.

The layers, lowest first: core/base, cube, particles, core (the physics and
the time loop), io, app. A file may include its own layer and those below;
tests/ and scripts/ are not layers. Prints each offending include with its
file and line.

  check_layers.py SOURCE_ROOT
"""
import pathlib
import re
import sys

LAYERS = ["core/base", "cube", "particles", "core", "io", "app"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(path):
    """The layer of a repository-relative path, or None outside the layers."""
    for rank, name in sorted(enumerate(LAYERS), key=lambda e: -len(e[1])):
        if path == name or path.startswith(name + "/"):
            return rank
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
            for number, line in enumerate(source.read_text().splitlines(), 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                target = match.group(1)
                theirs = layer_of(target)
                if theirs is None:
                    if "/" not in target:  # a bare name: the same folder, hence the same layer
                        continue
                    offences.append(f"{relative}:{number}: includes '{target}', which is in no layer")
                elif theirs > mine:
                    offences.append(f"{relative}:{number}: layer {LAYERS[mine]} includes '{target}' "
                                    f"of the higher layer {LAYERS[theirs]}")
    for offence in offences:
        print(offence)
    print(f"check_layers: {files} files, {len(offences)} upward include(s)")
    return 1 if offences or files == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
