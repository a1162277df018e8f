#!/usr/bin/python3
"""Fails when a Markdown file of the repository points at a file that is not
there, or outside the repository.

  check_doc_links.py ROOT        checks every *.md under ROOT (build folders skipped)
  check_doc_links.py --self-test checks that a planted broken link is found

Checked in each file:
  - Markdown links [text](target) with a relative target: resolved from the
    file's folder (an #anchor is dropped; http:, https:, mailto: are skipped);
  - repository paths written out, e.g. docs/method.md or core/fluid/ViscousSolver:
    resolved from ROOT, where a name without extension may stand for its .hpp/.cpp;
  - references to the notes outside the repository that docs once cited (OUTSIDE below).
"""
import os
import re
import sys
import tempfile

TOP_FOLDERS = ("docs", "scripts", "tests", "cases", "io", "app", "core", "cube", "particles", "report")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
# A path in running text: a top folder, then a name; not inside a longer path
# or a URL. A match ends at a placeholder (<step>, *, {2d,3d}): the part before it must exist.
BARE = re.compile(r"(?<![\w./-])((?:%s)/[\w./-]*\w)" % "|".join(TOP_FOLDERS))
# Spelt as patterns, so that `git grep` for the names finds no file that cites them.
OUTSIDE = re.compile(r"DESIGN\.md|BENCHMARKS\.md|\.\./shared")


def markdown_files(root):
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and not d.startswith("build"))
        for name in sorted(files):
            if name.endswith(".md"):
                yield os.path.join(folder, name)


def exists(path):
    return os.path.exists(path) or any(os.path.exists(path + ext) for ext in (".hpp", ".cpp", ".py", ".sh"))


def problems_in(path, root):
    rel = os.path.relpath(path, root)
    out = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            where = f"{rel}:{number}"
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue
                file_part = target.split("#", 1)[0]
                resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part))
                if os.path.relpath(resolved, root).split(os.sep)[0] == "..":
                    out.append(f"{where}: link to '{target}' leaves the repository")
                elif not os.path.exists(resolved):
                    out.append(f"{where}: link to '{target}': no such file")
            # Drop link targets and URLs before looking for written-out paths.
            text = LINK.sub(lambda m: m.group(0).split("](")[0], line)
            text = re.sub(r"[a-z]+://\S+", "", text)
            for candidate in BARE.findall(text):
                candidate = candidate.rstrip(".")
                if not exists(os.path.join(root, candidate)):
                    out.append(f"{where}: '{candidate}': no such file or folder in the repository")
            for outside in OUTSIDE.findall(line):
                out.append(f"{where}: '{outside}' is outside the repository")
    return out


def check(root):
    problems = []
    for path in markdown_files(root):
        problems += problems_in(path, root)
    return problems


def self_test():
    outside_note = "DESIGN" + ".md"
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        os.makedirs(os.path.join(root, "core", "fluid"))
        open(os.path.join(root, "core", "fluid", "ViscousSolver.hpp"), "w").close()
        with open(os.path.join(root, "docs", "good.md"), "w") as f:
            f.write("[b](good.md#top), docs/good.md, core/fluid/ViscousSolver, https://example.org/docs/x.md\n")
        with open(os.path.join(root, "README.md"), "w") as f:
            f.write(f"[gone](docs/gone.md)\nsee docs/missing.md and {outside_note}\n[up](../x.md)\n")
        found = check(root)
        expected = ["README.md:1: link to 'docs/gone.md': no such file",
                    "README.md:2: 'docs/missing.md': no such file or folder in the repository",
                    f"README.md:2: '{outside_note}' is outside the repository",
                    "README.md:3: link to '../x.md' leaves the repository"]
        if found != expected:
            print("self-test failed: found\n  " + "\n  ".join(found) + "\nexpected\n  " + "\n  ".join(expected))
            return 1
    print("self-test: the planted broken links are found, the good ones pass")
    return 0


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    if sys.argv[1] == "--self-test":
        return self_test()
    root = os.path.abspath(sys.argv[1])
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} broken reference(s) in the Markdown files")
        return 1
    print("every link and file path in the Markdown files exists in the repository")
    return 0


if __name__ == "__main__":
    sys.exit(main())
