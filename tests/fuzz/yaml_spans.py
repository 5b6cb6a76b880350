"""Where the scalars and keys of a case file sit: a reader of the YAML the examples use (block
mappings, flow mappings and sequences over several lines, plain and quoted scalars, comments),
enough for make_corpus.py to mutate one value or key in place and leave the rest of the text as
it was. Not a YAML parser: it never has to accept what the examples do not hold.

spans(text) -> list of Span(kind, path, start, end, text): kind 'key' (a mapping key), 'scalar'
(a value or a sequence item) or 'seq' (a whole flow sequence, brackets included); path is the
tuple of keys down to it (a sequence item's path ends with its index).
"""
from collections import namedtuple

Span = namedtuple("Span", "kind path start end text")


def _strip_comments(text):
    """The text with every comment blanked (same length, so offsets stay)."""
    out = list(text)
    quote = None
    i = 0
    while i < len(text):
        c = text[i]
        if quote:
            if c == "\\" and quote == '"':
                i += 2
                continue
            if c == quote:
                quote = None
        elif c in "\"'" and (i == 0 or text[i - 1] in " \t{[,:\n"):
            quote = c
        elif c == "#" and (i == 0 or text[i - 1] in " \t\n"):
            while i < len(text) and text[i] != "\n":
                out[i] = " "
                i += 1
            continue
        elif c == "\n":
            quote = None
        i += 1
    return "".join(out)


class _Reader:
    def __init__(self, text):
        self.t = _strip_comments(text)
        self.raw = text
        self.out = []

    def add(self, kind, path, a, b):
        self.out.append(Span(kind, tuple(path), a, b, self.raw[a:b]))

    def skip_ws(self, i, newlines=True):
        while i < len(self.t) and (self.t[i] in " \t" or (newlines and self.t[i] in "\r\n")):
            i += 1
        return i

    def quoted(self, i):
        q = self.t[i]
        j = i + 1
        while j < len(self.t) and self.t[j] != q:
            j += 2 if (self.t[j] == "\\" and q == '"') else 1
        return j + 1

    def flow(self, i, path):
        """A flow collection at i ('{' or '['); returns the offset after it."""
        start = i
        closing = "}" if self.t[i] == "{" else "]"
        is_map = closing == "}"
        i += 1
        index = 0
        while True:
            i = self.skip_ws(i)
            if i >= len(self.t):
                raise ValueError("unterminated flow collection at %d" % start)
            if self.t[i] == closing:
                i += 1
                break
            if is_map:
                k0 = i
                while self.t[i] not in ":,}\n":
                    i += 1
                key = self.t[k0:i].strip()
                self.add("key", path + [key], k0, k0 + len(self.t[k0:i].rstrip()))
                if self.t[i] != ":":
                    raise ValueError("flow mapping key without ':' at %d" % k0)
                i = self.skip_ws(i + 1)
                i = self.value(i, path + [key], flow=True)
            else:
                i = self.value(i, path + [index], flow=True)
                index += 1
            i = self.skip_ws(i)
            if self.t[i] == ",":
                i += 1
        if not is_map:
            self.add("seq", path, start, i)
        return i

    def value(self, i, path, flow):
        if self.t[i] in "{[":
            return self.flow(i, path)
        if self.t[i] in "\"'":
            j = self.quoted(i)
            self.add("scalar", path, i, j)
            return j
        j = i
        stops = ",]}\n" if flow else "\n"
        while j < len(self.t) and self.t[j] not in stops:
            j += 1
        end = i + len(self.t[i:j].rstrip())
        self.add("scalar", path, i, end)
        return j

    def lines(self):
        """(offset of the line, its indent, offset of its first character) of non-blank lines."""
        pos = 0
        for line in self.t.split("\n"):
            body = line.lstrip(" ")
            if body.strip():
                yield pos, len(line) - len(body), pos + len(line) - len(body)
            pos += len(line) + 1

    def block(self):
        stack = []  # (indent, key)
        skip_until = -1
        for _, indent, first in self.lines():
            if first < skip_until:
                continue  # inside a flow collection read already
            while stack and stack[-1][0] >= indent:
                stack.pop()
            path = [k for _, k in stack]
            colon = self.t.index(":", first)
            key = self.t[first:colon].strip()
            self.add("key", path + [key], first, first + len(key))
            i = self.skip_ws(colon + 1, newlines=False)
            if i >= len(self.t) or self.t[i] in "\r\n":
                j = self.skip_ws(i)
                if j < len(self.t) and self.t[j] in "{[":
                    i = j  # a flow collection on the lines below its key
                else:
                    stack.append((indent, key))
                    continue
            skip_until = self.value(i, path + [key], flow=False)


def spans(text):
    r = _Reader(text)
    r.block()
    return sorted(r.out, key=lambda s: (s.start, s.kind))


def options(text):
    """The options a case file stands for, {"-mesh_file": "..."} (lists joined by commas)."""
    out = {}
    for s in spans(text):
        if s.kind == "seq":
            items = [x.text for x in spans(text) if x.kind == "scalar" and
                     x.path[:-1] == s.path and isinstance(x.path[-1], int)]
            out["-" + "_".join(s.path)] = ",".join(items)
        elif s.kind == "scalar" and not isinstance(s.path[-1], int):
            out["-" + "_".join(s.path)] = s.text
    return out


if __name__ == "__main__":
    import sys
    for f in sys.argv[1:]:
        print("==", f)
        for k, v in options(open(f).read()).items():
            print("  %s %s" % (k, v))
