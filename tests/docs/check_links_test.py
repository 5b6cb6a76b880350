#!/usr/bin/env python3
"""The link check must catch what it is for: check_links.py on small trees with one offence each,
and on a copy of the repository with a broken link added.

    check_links_test.py CHECK_LINKS.py SOURCE_DIR WORK_DIR

WORK_DIR is emptied and filled with the trees. Each case runs the checker and expects its exit
status and, for an offence, the line `file:line: ...` naming it; a clean tree must pass with no
offence. Exits 1 naming every case that failed.
"""

import os
import shutil
import subprocess
import sys

# Spelled in pieces, so that this file mentions none of them (the check reads it too).
SIBLING = "../" + "shared/"
MATH_NOTE = "HINGE" + "_MATH.md"
BARE_LIST = "BENCH" + "MARKS.md"
BARE_DESIGN = "DES" + "IGN.md"
ABS_WORK = "/" + "work/main/meshes/square.geo"
ABS_TMP = "/" + "tmp/results"

CLEAN = {
    "README.md": "# Project\n\nSee [the guide](docs/guide/README.md#first-steps) and\n"
                 "[its options](docs/guide/README.md#options-and-defaults-for--x).\n"
                 "![a plot](docs/plot.png) [source](src/main.cpp) [folder](src/)\n"
                 "[mail](mailto:a@b.c) [web](https://example.org/x.md#nothing)\n"
                 "`[not a link](missing.md)`\n\n```\n[in a code block](missing.md)\n```\n",
    "docs/guide/README.md": "# Guide\n\n## First steps\n\nText [back](../../README.md) and "
                            "[here](#first-steps), [there](#guide).\n\n"
                            "## Options and defaults (for `-x`)\n\n## First steps\n\n"
                            "[the second](#first-steps-1) [ref]\n\n[ref]: ../benchmarks.md\n",
    "docs/benchmarks.md": "Setext heading\n==============\n\n[up](#setext-heading)\n",
    "docs/plot.png": b"\x89PNG\r\n\x1a\n\0\0\0binary " + ABS_TMP.encode(),
    "src/main.cpp": "// main: see docs/benchmarks.md and docs/guide/README.md\nint main() {}\n",
    ".gitignore": "build*/\nresults/\n",
    # Ignored folders hold anything: never checked.
    "build/notes.txt": SIBLING + MATH_NOTE + "\n",
    "results/x/summary.md": "[gone](nowhere.md) " + ABS_WORK + "\n",
}

# (name, file, text appended to it (its line: the offence's), a word its message must contain)
BROKEN = [
    ("missing file", "README.md", "[gone](docs/nowhere.md)\n", "no such file"),
    ("missing anchor", "docs/guide/README.md", "[x](../benchmarks.md#no-such-heading)\n",
     "has no heading"),
    ("missing local anchor", "docs/benchmarks.md", "[x](#nope)\n", "has no heading"),
    ("outside the tree", "docs/guide/README.md", "[up](../../../elsewhere.md)\n",
     "outside the repository"),
    ("image", "README.md", "![plot](docs/missing.png)\n", "no such file"),
    ("reference definition", "docs/guide/README.md", "[r2]: ../missing.md\n", "no such file"),
    ("html link", "README.md", '<a href="docs/gone.md">x</a>\n', "no such file"),
    ("sibling folder", "src/main.cpp", "// " + SIBLING + "notes.md\n", "outside"),
    ("math note", "src/main.cpp", "// (" + MATH_NOTE[:-3] + " section 5)\n", "outside"),
    ("bare list", "docs/guide/README.md", "as in " + BARE_LIST + "\n", "no file"),
    ("bare design", "src/main.cpp", "// " + BARE_DESIGN + " layer 1\n", "no file"),
    ("absolute work path", "src/main.cpp", 'const char *m = "' + ABS_WORK + '";\n',
     "absolute path"),
    ("absolute tmp path", "README.md", "mpiexec ... -output " + ABS_TMP + "\n",
     "absolute path"),
]


def write_tree(root, extra=None):
    shutil.rmtree(root, ignore_errors=True)
    for rel, text in CLEAN.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        mode = "wb" if isinstance(text, bytes) else "w"
        with open(path, mode) as f:
            f.write(text)
            if extra and extra[0] == rel:
                f.write(extra[1])


def run(checker, root):
    r = subprocess.run([sys.executable, checker, root], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True)
    return r.returncode, r.stdout


def git_init(root):
    """Make root a git work tree (its files untracked but not ignored); False without git."""
    try:
        subprocess.run(["git", "init", "-q", root], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        return True
    except (OSError, subprocess.CalledProcessError):
        return False


def main(argv):
    checker, source, work = (os.path.abspath(a) for a in argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    failures = []

    for with_git in (False, True):
        mode = "git" if with_git else "no git"
        root = os.path.join(work, "tree")
        write_tree(root)
        if with_git and not git_init(root):
            print("git not found: the git mode is not tested")
            continue
        rc, out = run(checker, root)
        if rc != 0 or "0 offence(s)" not in out:
            failures.append("clean tree (%s): status %d\n%s" % (mode, rc, out))
        for name, rel, text, word in BROKEN:
            line = len(CLEAN[rel].splitlines()) + 1
            write_tree(root, (rel, text))
            if with_git:
                git_init(root)
            rc, out = run(checker, root)
            want = "%s:%d:" % (rel, line)
            hit = [l for l in out.splitlines() if l.startswith(want) and word in l]
            offences = [l for l in out.splitlines() if not l.startswith("check_links.py:")]
            if rc != 1 or not hit or len(offences) != 1:
                failures.append("%s (%s): expected status 1 and one offence '%s ...%s...', got "
                                "status %d:\n%s" % (name, mode, want, word, rc, out))

    # A copy of the repository (what the checker itself would check) with a broken link added
    # to README.md: reported, beside exactly what the repository itself reports.
    rc0, out0 = run(checker, source)
    copy = os.path.join(work, "repository")
    listing = subprocess.run([sys.executable, "-c",
                              "import sys; sys.path.insert(0, sys.argv[1]); import check_links; "
                              "print('\\n'.join(check_links.repo_files(sys.argv[2])))",
                              os.path.dirname(checker), source],
                             stdout=subprocess.PIPE, universal_newlines=True, check=True)
    for rel in listing.stdout.split("\n"):
        if not rel:
            continue
        dest = os.path.join(copy, rel)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copy2(os.path.join(source, rel), dest)
    for extra in (".gitignore",):
        if os.path.isfile(os.path.join(source, extra)):
            shutil.copy2(os.path.join(source, extra), os.path.join(copy, extra))
    with open(os.path.join(copy, "README.md")) as f:
        n = len(f.read().splitlines())
    with open(os.path.join(copy, "README.md"), "a") as f:
        f.write("\nSee [the lost page](docs/guide/no_such_page.md).\n")
    rc1, out1 = run(checker, copy)
    want = "README.md:%d: link 'docs/guide/no_such_page.md': no such file" % (n + 2)
    before = [l for l in out0.splitlines() if not l.startswith("check_links.py:")]
    after = [l for l in out1.splitlines() if not l.startswith("check_links.py:")]
    hit = [l for l in after if l.startswith(want)]
    if rc1 != 1 or len(hit) != 1:
        failures.append("the copy with a broken link: expected '%s ...', got status %d:\n%s"
                        % (want, rc1, out1))
    elif sorted(set(after) - set(hit)) != sorted(before):
        failures.append("the copy reports other offences than the repository:\nrepository:\n%s\n"
                        "copy:\n%s" % (out0, out1))

    for f in failures:
        print("FAILED: " + f)
    print("check_links_test.py: %d of %d case(s) failed"
          % (len(failures), 2 * (1 + len(BROKEN)) + 1))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
