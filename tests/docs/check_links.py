#!/usr/bin/env python3
"""Check the documentation's links and the repository's references to files outside it.

    check_links.py [SOURCE_DIR]

SOURCE_DIR is the repository's top folder (default: two folders above this script). Every
offence is printed as `file:line: what` (file relative to SOURCE_DIR); the exit status is 1 when
there is any, 0 otherwise.

(a) Links. In README.md and every docs/**/*.md, each relative link or image ([text](target),
    ![alt](target), [ref]: target, <a href="target">, <img src="target">) must resolve to a file
    or folder inside the repository, and a `#anchor` on a Markdown file (or a bare `#anchor`, on
    the file itself) must name one of its headings, slugged as GitHub does (lower case,
    punctuation but '-' and '_' dropped, spaces to '-', '-1', '-2', ... for repeats), or an
    explicit <a name=...> / id=... anchor. Links with a scheme (https:, mailto:, ...) are not
    checked; neither is text inside code spans or fenced code blocks.
(b) Paths outside the repository. No file of the repository may mention the design notes and
    benchmark lists that were kept beside it (the notes of the hinge and mid-edge mathematics,
    a sibling `shared` folder, a design or benchmark list by a bare name that is no file here)
    or an absolute path under the machine's work or temporary folders: they do not exist in a
    clone. The files are those git knows (`git ls-files --cached --others --exclude-standard`:
    tracked, and new files not ignored), or, without git, every file under SOURCE_DIR but .git,
    the build folders and what the top .gitignore names. Binary files are skipped.
"""

import fnmatch
import os
import re
import subprocess
import sys
import unicodedata
from urllib.parse import unquote

# The forbidden names are spelled in pieces, so that this file does not mention them itself.
_MATH_NOTES = r"\b(?:HINGE|MIDEDGE)" + r"_MATH(?:\.md)?\b"
_SIBLING = r"\.\./" + r"shared\b[\w./-]*"
_BARE_NOTES = r"[\w./-]*\b(?:BENCH" + r"MARKS|DES" + r"IGN)\.md\b"
_ABSOLUTE = r"(?<![\w.~$-])/(?:wo" + r"rk|t" + r"mp)(?:/[\w.+-]*)*(?![\w.-])"

OUTSIDE_PATTERNS = [
    (re.compile(_SIBLING), "a path outside the repository (a sibling folder of it)"),
    (re.compile(_MATH_NOTES), "a note outside the repository (cite the page of docs/theory instead)"),
    (re.compile(_BARE_NOTES), None),  # an offence only when it is no file of the repository
    (re.compile(_ABSOLUTE), "an absolute path on this machine (not in a clone: use a path "
                            "relative to the repository)"),
]

BUILD_DIRS = re.compile(r"^(build.*|results|__pycache__|\.git)$")

FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*(<[^>]*>|[^)\s]+)(?:\s+[\"'(][^)]*)?\s*\)")
REF_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*(<[^>]*>|\S+)")
HTML_LINK = re.compile(r"<(?:a|img)\b[^>]*?\b(?:href|src)\s*=\s*[\"']([^\"']+)[\"']", re.I)
HTML_ANCHOR = re.compile(r"<[^>]*\b(?:name|id)\s*=\s*[\"']([^\"']+)[\"']", re.I)
ATX = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
SETEXT = re.compile(r"^\s{0,3}(=+|-+)\s*$")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def read_lines(path):
    """The file's lines, or None for a binary or unreadable file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", errors="replace").splitlines()


def gitignore_patterns(root):
    pats = []
    lines = read_lines(os.path.join(root, ".gitignore")) or []
    for line in lines:
        line = line.strip()
        if line and not line.startswith("#") and not line.startswith("!"):
            pats.append(line)
    return pats


def ignored(rel, is_dir, patterns):
    name = os.path.basename(rel)
    for p in patterns:
        dir_only = p.endswith("/")
        q = p.rstrip("/")
        if dir_only and not is_dir:
            continue
        if "/" in q.lstrip("/"):
            if fnmatch.fnmatch(rel, q.lstrip("/")):
                return True
        elif fnmatch.fnmatch(name, q):
            return True
    return False


def walk_files(root):
    """Every file under root but .git, build folders and what .gitignore names."""
    patterns = gitignore_patterns(root)
    out = []
    for d, dirs, files in os.walk(root):
        reld = os.path.relpath(d, root)
        reld = "" if reld == "." else reld
        keep = []
        for x in sorted(dirs):
            rel = os.path.join(reld, x)
            if BUILD_DIRS.match(x) or ignored(rel, True, patterns):
                continue
            keep.append(x)
        dirs[:] = keep
        for x in sorted(files):
            rel = os.path.join(reld, x)
            if not ignored(rel, False, patterns):
                out.append(rel)
    return out


def repo_files(root):
    """The files git knows (tracked, and new ones not ignored), else a walk of the tree."""
    try:
        r = subprocess.run(
            ["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True)
        top = subprocess.run(["git", "-C", root, "rev-parse", "--show-toplevel"],
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True)
        if os.path.realpath(top.stdout.decode().strip()) != os.path.realpath(root):
            raise RuntimeError("not the top of a git work tree")
        names = [n for n in r.stdout.decode("utf-8", "replace").split("\0") if n]
        return sorted({n for n in names if os.path.isfile(os.path.join(root, n))})
    except (OSError, subprocess.CalledProcessError, RuntimeError):
        return walk_files(root)


def heading_text(raw):
    """The text GitHub renders for a heading's Markdown (links, code, emphasis, HTML)."""
    t = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)
    t = re.sub(r"<[^>]+>", "", t)
    t = t.replace("`", "")
    t = re.sub(r"(\*\*|__|\*|(?<!\w)_|_(?!\w))", "", t)
    return t


def slug(text):
    s = []
    for ch in heading_text(text).strip().lower():
        cat = unicodedata.category(ch)
        if ch in "-_" or cat[0] in "LN" or cat == "Mn":
            s.append(ch)
        elif ch == " ":
            s.append("-")
    return "".join(s)


def anchors_of(path, cache):
    if path in cache:
        return cache[path]
    names = set()
    counts = {}
    lines = read_lines(path) or []
    in_fence = None
    prev = None
    for line in lines:
        m = FENCE.match(line)
        if m:
            mark = m.group(1)[0]
            if in_fence is None:
                in_fence = mark
            elif in_fence == mark:
                in_fence = None
            prev = None
            continue
        if in_fence:
            continue
        for a in HTML_ANCHOR.findall(line):
            names.add(a)
        text = None
        m = ATX.match(line)
        if m:
            text = m.group(2)
        elif prev is not None and prev.strip() and SETEXT.match(line) and not prev.startswith(" " * 4):
            if not re.match(r"^\s*([-*+]|\d+\.)\s", prev) and not ATX.match(prev):
                text = prev.strip()
        if text is not None:
            base = slug(text)
            n = counts.get(base, 0)
            counts[base] = n + 1
            names.add(base if n == 0 else "%s-%d" % (base, n))
        prev = line
    cache[path] = names
    return names


def inside(root, path):
    root = os.path.realpath(root)
    p = os.path.realpath(path)
    return p == root or p.startswith(root + os.sep)


def check_links(root, rel, cache, offences):
    path = os.path.join(root, rel)
    lines = read_lines(path)
    if lines is None:
        return
    in_fence = None
    for no, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if m:
            mark = m.group(1)[0]
            if in_fence is None:
                in_fence = mark
            elif in_fence == mark:
                in_fence = None
            continue
        if in_fence:
            continue
        text = CODE_SPAN.sub(lambda m: " " * len(m.group(0)), line)
        targets = [t.group(1) for t in INLINE_LINK.finditer(text)]
        targets += [t.group(1) for t in REF_DEF.finditer(text)]
        targets += [t.group(1) for t in HTML_LINK.finditer(text)]
        for target in targets:
            target = target.strip("<>")
            if not target or SCHEME.match(target) or target.startswith("//"):
                continue
            file_part, _, anchor = target.partition("#")
            file_part = unquote(file_part.split("?")[0])
            if file_part:
                if file_part.startswith("/"):
                    dest = os.path.join(root, file_part.lstrip("/"))
                else:
                    dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part))
                if not inside(root, dest):
                    offences.append((rel, no, "link '%s' leads outside the repository" % target))
                    continue
                if not os.path.exists(dest):
                    offences.append((rel, no, "link '%s': no such file in the repository"
                                     % target))
                    continue
            else:
                dest = path
            if anchor and os.path.isfile(dest) and dest.endswith(".md"):
                if unquote(anchor).lower() not in {a.lower() for a in anchors_of(dest, cache)}:
                    offences.append((rel, no, "link '%s': %s has no heading '#%s'"
                                     % (target, os.path.relpath(dest, root), anchor)))


def check_outside(root, rel, files, offences):
    lines = read_lines(os.path.join(root, rel))
    if lines is None:
        return
    here = os.path.dirname(rel)
    for no, line in enumerate(lines, 1):
        taken = []
        for pattern, what in OUTSIDE_PATTERNS:
            for m in pattern.finditer(line):
                if any(m.start() < e and s < m.end() for s, e in taken):
                    continue
                token = m.group(0)
                if what is None:
                    cands = {os.path.normpath(os.path.join(here, token)), os.path.normpath(token)}
                    if cands & files:
                        continue
                    msg = "'%s' is no file of the repository (cite the page that holds it: " \
                          "docs/benchmarks.md, docs/theory/..., docs/guide/...)" % token
                else:
                    msg = "'%s': %s" % (token, what)
                taken.append((m.start(), m.end()))
                offences.append((rel, no, msg))


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    if not os.path.isdir(root):
        print("check_links.py: %s is not a folder" % root, file=sys.stderr)
        return 2
    files = repo_files(root)
    fileset = set(files)
    docs = [f for f in files if f == "README.md" or (f.startswith("docs/") and f.endswith(".md"))]
    offences = []
    cache = {}
    for rel in docs:
        check_links(root, rel, cache, offences)
    for rel in files:
        check_outside(root, rel, fileset, offences)
    for rel, no, what in sorted(set(offences), key=lambda o: (o[0], o[1], o[2])):
        print("%s:%d: %s" % (rel, no, what))
    n = len(set(offences))
    print("check_links.py: %d offence(s) in %d file(s) checked (%d Markdown page(s) for links)"
          % (n, len(files), len(docs)))
    return 1 if n else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
