// The structure of a .msh file before gmsh reads it (src/mesh/msh_check.hpp): every section of
// formats 2 and 4.1, ASCII and binary, must hold exactly the records its counts declare, each of
// the size its element type or block header gives, and end with its $End line.
#include "msh_check.hpp"

#include "thinshell/mesh/surface_mesh.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

namespace thinshell::msh_check {

namespace {

class Reader {
public:
  Reader(const std::string &path, std::string data, const TypeInfo &types)
      : path_(path), d_(std::move(data)), types_(types) {}

  MshFacts run() {
    std::size_t b, e;
    line(b, e); // $MeshFormat (the caller checked it)
    if (!line(b, e) || !tokens(b, e) || toks_.size() < 3) return facts_; // gmsh says what
    double version;
    long long file_type, data_size;
    if (!real(0, version) || !integer(1, file_type) || !integer(2, data_size)) return facts_;
    if (version >= 2 && version < 3)
      major_ = 2;
    else if (std::fabs(version - 4.1) < 1e-9)
      major_ = 4;
    else
      return facts_; // other versions: gmsh reads them or rejects them itself
    binary_ = file_type == 1;
    if (binary_) {
      if (data_size != 8)
        fail("a binary file with data size " + std::to_string(data_size) + " (gmsh writes 8)", b);
      need(4, "the endianness word of the binary format");
      std::uint32_t one;
      std::memcpy(&one, &d_[p_], 4);
      if (one != 1 && one != 0x01000000u)
        fail("the endianness word of the binary format is neither 1 nor a byte-swapped 1", p_);
      swap_ = one != 1;
      p_ += 4;
    }
    while (line(b, e)) {
      if (e == b || d_[b] != '$') continue; // gmsh skips what lies between sections
      const std::string name = trimmed(d_.substr(b, e - b));
      if (name == "$Nodes")
        major_ == 2 ? nodes2() : nodes4();
      else if (name == "$Elements")
        major_ == 2 ? elements2() : elements4();
      else if (name == "$Entities" && major_ == 4)
        entities4();
      else if (name == "$PhysicalNames")
        physical_names();
      // Anything else (an $End line, $Periodic, $NodeData, ...): gmsh skips to the next '$'.
    }
    // Two surface elements with one tag: gmsh's format 2 reader keeps one of them, silently.
    std::sort(surface_tags_.begin(), surface_tags_.end());
    const auto dup = std::adjacent_find(surface_tags_.begin(), surface_tags_.end());
    if (dup != surface_tags_.end()) {
      const std::uint64_t first = *dup;
      const auto n =
          surface_tags_.size() -
          static_cast<std::size_t>(std::unique(surface_tags_.begin(), surface_tags_.end()) -
                                   surface_tags_.begin());
      throw MeshError("mesh '" + path_ + "': " + std::to_string(n) +
                      " surface element tag(s) used more than once, the first " +
                      std::to_string(first) +
                      "; every element needs a tag of its own (renumber the elements in gmsh)");
    }
    return facts_;
  }

private:
  const std::string &path_;
  std::string d_;
  const TypeInfo &types_;
  std::size_t p_ = 0;
  bool binary_ = false, swap_ = false;
  int major_ = 0;
  std::vector<std::pair<std::size_t, std::size_t>> toks_;
  std::vector<ElementType> cache_; // by element type
  std::vector<std::uint64_t> surface_tags_;
  MshFacts facts_;

  static std::string trimmed(const std::string &s) {
    const auto e = s.find_last_not_of(" \t\r");
    return e == std::string::npos ? "" : s.substr(0, e + 1);
  }

  // The line that starts at b, for a message: at most 60 characters, anything but printable
  // ASCII shown as '?'.
  std::string quote(std::size_t b) const {
    std::string s;
    for (std::size_t i = b; i < d_.size() && d_[i] != '\n' && d_[i] != '\r'; ++i) {
      if (s.size() == 60) return s + "...";
      const unsigned char c = static_cast<unsigned char>(d_[i]);
      s += c >= 32 && c < 127 ? static_cast<char>(c) : '?';
    }
    return s;
  }

  [[noreturn]] void fail(const std::string &what, std::size_t at) const {
    at = std::min(at, d_.size());
    std::string where;
    if (binary_) {
      where = "at byte " + std::to_string(at);
    } else {
      const auto n = std::count(d_.begin(), d_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
      where = "at line " + std::to_string(n + 1);
    }
    throw MeshError("cannot read mesh '" + path_ + "': " + what + ", " + where +
                    " (is the file truncated or corrupt?)");
  }

  // The next line from p_, without its line end; false at the end of the file.
  bool line(std::size_t &b, std::size_t &e) {
    if (p_ >= d_.size()) return false;
    b = p_;
    std::size_t n = d_.find('\n', p_);
    if (n == std::string::npos) n = d_.size();
    e = n;
    if (e > b && d_[e - 1] == '\r') --e;
    p_ = n < d_.size() ? n + 1 : n;
    return true;
  }

  // The whitespace-separated tokens of [b, e) into toks_; false when there is none.
  bool tokens(std::size_t b, std::size_t e) {
    toks_.clear();
    for (std::size_t i = b; i < e;) {
      while (i < e && (d_[i] == ' ' || d_[i] == '\t' || d_[i] == '\r'))
        ++i;
      const std::size_t s = i;
      while (i < e && d_[i] != ' ' && d_[i] != '\t' && d_[i] != '\r')
        ++i;
      if (i > s) toks_.emplace_back(s, i);
    }
    return !toks_.empty();
  }

  // Token k as a number (the whole token).
  bool text(std::size_t k, char *buf, std::size_t size) const {
    const auto [s, e] = toks_[k];
    if (e - s >= size) return false;
    std::memcpy(buf, &d_[s], e - s);
    buf[e - s] = '\0';
    return true;
  }
  bool integer(std::size_t k, long long &v) const {
    char buf[64], *end;
    if (!text(k, buf, sizeof buf)) return false;
    errno = 0;
    v = std::strtoll(buf, &end, 10);
    return *end == '\0' && end != buf && errno == 0;
  }
  bool count(std::size_t k, std::uint64_t &v) const {
    char buf[64], *end;
    if (!text(k, buf, sizeof buf) || buf[0] == '-') return false;
    errno = 0;
    v = std::strtoull(buf, &end, 10);
    return *end == '\0' && end != buf && errno == 0;
  }
  bool real(std::size_t k, double &v) const {
    char buf[512], *end;
    if (!text(k, buf, sizeof buf)) return false;
    v = std::strtod(buf, &end); // nan, inf and overflow read as gmsh reads them: checked later
    return *end == '\0' && end != buf;
  }

  // ASCII: the next non-blank line of a section, tokenized; it must not start a new section.
  std::size_t record(const char *section, std::uint64_t done, std::uint64_t total,
                     const char *items) {
    std::size_t b = p_, e;
    while (true) {
      if (!line(b, e))
        fail("the " + std::string(section) + " section ends with the file after " +
                 std::to_string(done) + " of the " + std::to_string(total) + " " + items +
                 " it declares",
             d_.size());
      if (tokens(b, e)) break;
    }
    if (d_[toks_[0].first] == '$')
      fail("the " + std::string(section) + " section ends after " + std::to_string(done) +
               " of the " + std::to_string(total) + " " + items + " it declares",
           b);
    return b;
  }

  // The section's end: its $End line next (ASCII: after blank lines; binary: after the line
  // end that follows the data).
  void end(const char *section, const char *items, std::uint64_t total) {
    const std::string want = std::string("$End") + (section + 1);
    std::size_t b = p_, e;
    while (line(b, e))
      if (tokens(b, e)) {
        if (trimmed(d_.substr(toks_[0].first, e - toks_[0].first)) == want) return;
        fail("the " + std::string(section) + " section holds more than the " +
                 std::to_string(total) + " " + items + " it declares (or lacks its " + want +
                 " line)",
             b);
      }
    fail("the " + std::string(section) + " section has no " + want + " line", d_.size());
  }

  std::uint64_t header_count(const char *section, std::size_t field, std::size_t fields) {
    std::size_t b = p_, e;
    if (!line(b, e) || !tokens(b, e) || toks_.size() < fields)
      fail("the " + std::string(section) + " section's header is not " +
               (fields == 1 ? std::string("a count") : std::to_string(fields) + " numbers"),
           b);
    std::uint64_t v;
    for (std::size_t k = 0; k < fields; ++k)
      if (!count(k, v))
        fail("the " + std::string(section) + " section's header '" + quote(b) + "' is not " +
                 std::to_string(fields) + " non-negative integer(s)",
             b);
    count(field, v);
    return v;
  }

  // Binary reads.
  void need(std::uint64_t bytes, const std::string &what) const {
    if (bytes > d_.size() - std::min(p_, d_.size()))
      fail(what + " needs " + std::to_string(bytes) + " bytes, but only " +
               std::to_string(d_.size() - std::min(p_, d_.size())) + " follow",
           p_);
  }
  template <class T> T get() {
    need(sizeof(T), "a binary record");
    T v;
    std::memcpy(&v, &d_[p_], sizeof v);
    if (swap_) {
      auto *c = reinterpret_cast<unsigned char *>(&v);
      for (std::size_t i = 0; i < sizeof v / 2; ++i)
        std::swap(c[i], c[sizeof v - 1 - i]);
    }
    p_ += sizeof v;
    return v;
  }
  // n records of `size` bytes must follow.
  void skip(std::uint64_t n, std::uint64_t size, const std::string &what) {
    const std::uint64_t left = d_.size() - std::min(p_, d_.size());
    if (size > 0 && n > left / size)
      fail(what + " declare " + std::to_string(n) + " records of " + std::to_string(size) +
               " bytes, but only " + std::to_string(left) + " bytes follow",
           p_);
    p_ += n * size;
  }

  ElementType type_of(long long type, std::size_t at) {
    ElementType t;
    if (type > 0 && type <= 1000) {
      if (cache_.empty()) cache_.assign(1001, ElementType{-1, 0});
      if (cache_[type].nodes < 0) cache_[type] = types_(static_cast<int>(type));
      t = cache_[type];
    }
    if (t.nodes <= 0)
      fail("element type " + std::to_string(type) + " is not a gmsh element type", at);
    return t;
  }
  // A surface element's tag, and its type when it is no 3-node triangle.
  void note(long long type, const ElementType &t, std::uint64_t tag) {
    if (t.dim != 2) return;
    surface_tags_.push_back(tag);
    if (type != 2) facts_.other_surface_elements[static_cast<int>(type)].push_back(tag);
  }

  void nodes2() {
    const std::uint64_t n = header_count("$Nodes", 0, 1);
    if (binary_) {
      skip(n, 4 + 3 * 8, "the $Nodes section's " + std::to_string(n) + " nodes");
    } else {
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::size_t b = record("$Nodes", i, n, "nodes");
        long long tag;
        double x;
        bool ok = toks_.size() == 4 && integer(0, tag);
        for (std::size_t k = 1; ok && k < 4; ++k)
          ok = real(k, x);
        if (!ok) fail("the node record '" + quote(b) + "' is not a tag and 3 coordinates", b);
      }
    }
    end("$Nodes", "nodes", n);
  }

  void elements2() {
    const std::uint64_t n = header_count("$Elements", 0, 1);
    if (binary_) {
      for (std::uint64_t done = 0; done < n;) {
        const std::size_t at = p_;
        const long long type = get<std::int32_t>(), k = get<std::int32_t>(),
                        ntags = get<std::int32_t>();
        const ElementType t = type_of(type, at);
        if (k <= 0 || static_cast<std::uint64_t>(k) > n - done || ntags < 0)
          fail("an element block of " + std::to_string(k) + " elements with " +
                   std::to_string(ntags) + " tags each, where " + std::to_string(n - done) +
                   " of the " + std::to_string(n) + " elements are left",
               at);
        const std::uint64_t size = 4 * (1 + static_cast<std::uint64_t>(ntags) + t.nodes);
        const std::size_t first = p_;
        skip(static_cast<std::uint64_t>(k), size, "the element block's records");
        if (t.dim == 2)
          for (long long i = 0; i < k; ++i) {
            std::int32_t tag;
            std::memcpy(&tag, &d_[first + i * size], 4);
            note(type, t, static_cast<std::uint64_t>(swap_ ? __builtin_bswap32(tag) : tag));
          }
        done += static_cast<std::uint64_t>(k);
      }
    } else {
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::size_t b = record("$Elements", i, n, "elements");
        long long tag, type, ntags, v;
        bool ok = toks_.size() >= 3 && integer(0, tag) && integer(1, type) && integer(2, ntags) &&
                  ntags >= 0;
        if (!ok) fail("the element record '" + quote(b) + "' is malformed", b);
        const ElementType t = type_of(type, b);
        const std::size_t want = 3 + static_cast<std::size_t>(ntags) + t.nodes;
        for (std::size_t k = 3; ok && k < toks_.size(); ++k)
          ok = integer(k, v);
        if (!ok || toks_.size() != want)
          fail("element " + std::to_string(tag) + " (type " + std::to_string(type) + ") has " +
                   std::to_string(toks_.size()) + " numbers, expected " + std::to_string(want) +
                   " (tag, type, tag count, " + std::to_string(ntags) + " tag(s), " +
                   std::to_string(t.nodes) + " node(s))",
               b);
        note(type, t, static_cast<std::uint64_t>(tag));
      }
    }
    end("$Elements", "elements", n);
  }

  void entities4() {
    std::uint64_t n[4];
    if (binary_) {
      for (auto &c : n)
        c = get<std::uint64_t>();
      for (int dim = 0; dim < 4; ++dim)
        for (std::uint64_t i = 0; i < n[dim]; ++i) {
          need(4 + (dim ? 48 : 24) + 8, "an entity record");
          p_ += 4 + (dim ? 48 : 24);
          skip(get<std::uint64_t>(), 4, "an entity's physical tags");
          if (dim) skip(get<std::uint64_t>(), 4, "an entity's bounding entities");
        }
    } else {
      header_count("$Entities", 0, 4);
      for (int k = 0; k < 4; ++k)
        count(static_cast<std::size_t>(k), n[k]);
      const std::uint64_t total = n[0] + n[1] + n[2] + n[3];
      std::uint64_t done = 0;
      for (int dim = 0; dim < 4; ++dim)
        for (std::uint64_t i = 0; i < n[dim]; ++i, ++done) {
          const std::size_t b = record("$Entities", done, total, "entities");
          const std::size_t at = dim ? 7 : 4; // the physical tag count
          std::uint64_t phys = 0, bound = 0;
          bool ok = toks_.size() > at && count(at, phys) && phys < toks_.size();
          if (ok && dim) ok = toks_.size() > at + 1 + phys && count(at + 1 + phys, bound);
          if (!ok || toks_.size() != at + 1 + phys + (dim ? 1 + bound : 0))
            fail("the entity record '" + quote(b) + "' does not hold the tags it counts", b);
        }
    }
    end("$Entities", "entities", n[0] + n[1] + n[2] + n[3]);
  }

  void nodes4() {
    std::uint64_t blocks, n;
    if (binary_) {
      blocks = get<std::uint64_t>();
      n = get<std::uint64_t>();
      get<std::uint64_t>(); // the smallest and the largest tag
      get<std::uint64_t>();
    } else {
      header_count("$Nodes", 0, 4);
      count(0, blocks);
      count(1, n);
    }
    std::uint64_t done = 0;
    for (std::uint64_t k = 0; k < blocks; ++k) {
      const std::size_t at = p_;
      long long dim, par;
      std::uint64_t m;
      if (binary_) {
        dim = get<std::int32_t>();
        get<std::int32_t>();
        par = get<std::int32_t>();
        m = get<std::uint64_t>();
      } else {
        const std::size_t b = record("$Nodes", done, n, "nodes");
        if (toks_.size() != 4 || !integer(0, dim) || !integer(2, par) || !count(3, m))
          fail("the node block header '" + quote(b) + "' is malformed", b);
      }
      if (dim < 0 || dim > 3 || par < 0 || par > 1 || m > n - done)
        fail("a node block of dimension " + std::to_string(dim) + " claims " + std::to_string(m) +
                 " nodes, where " + std::to_string(n - done) + " of the " + std::to_string(n) +
                 " nodes are left",
             at);
      const std::size_t width = 3 + static_cast<std::size_t>(par ? dim : 0);
      if (binary_) {
        skip(m, 8, "a node block's tags");
        skip(m, 8 * width, "a node block's coordinates");
      } else {
        std::uint64_t tag;
        double x;
        for (std::uint64_t i = 0; i < m; ++i) {
          const std::size_t b = record("$Nodes", done + i, n, "nodes");
          if (toks_.size() != 1 || !count(0, tag))
            fail("the node tag line '" + quote(b) + "' is not one tag", b);
        }
        for (std::uint64_t i = 0; i < m; ++i) {
          const std::size_t b = record("$Nodes", done + i, n, "nodes");
          bool ok = toks_.size() == width;
          for (std::size_t c = 0; ok && c < width; ++c)
            ok = real(c, x);
          if (!ok)
            fail("the coordinate line '" + quote(b) + "' is not " + std::to_string(width) +
                     " numbers",
                 b);
        }
      }
      done += m;
    }
    if (done != n)
      fail("the $Nodes section declares " + std::to_string(n) + " nodes, but its " +
               std::to_string(blocks) + " block(s) hold " + std::to_string(done),
           p_);
    end("$Nodes", "nodes", n);
  }

  void elements4() {
    std::uint64_t blocks, n;
    if (binary_) {
      blocks = get<std::uint64_t>();
      n = get<std::uint64_t>();
      get<std::uint64_t>();
      get<std::uint64_t>();
    } else {
      header_count("$Elements", 0, 4);
      count(0, blocks);
      count(1, n);
    }
    std::uint64_t done = 0;
    for (std::uint64_t k = 0; k < blocks; ++k) {
      const std::size_t at = p_;
      long long dim, type;
      std::uint64_t m;
      if (binary_) {
        dim = get<std::int32_t>();
        get<std::int32_t>();
        type = get<std::int32_t>();
        m = get<std::uint64_t>();
      } else {
        const std::size_t b = record("$Elements", done, n, "elements");
        if (toks_.size() != 4 || !integer(0, dim) || !integer(2, type) || !count(3, m))
          fail("the element block header '" + quote(b) + "' is malformed", b);
      }
      const ElementType t = type_of(type, at);
      if (dim < 0 || dim > 3 || m > n - done)
        fail("an element block of dimension " + std::to_string(dim) + " claims " +
                 std::to_string(m) + " elements, where " + std::to_string(n - done) + " of the " +
                 std::to_string(n) + " elements are left",
             at);
      const std::size_t width = 1 + static_cast<std::size_t>(t.nodes);
      if (binary_) {
        const std::size_t first = p_;
        skip(m, 8 * width, "an element block's records");
        if (t.dim == 2)
          for (std::uint64_t i = 0; i < m; ++i) {
            std::uint64_t tag;
            std::memcpy(&tag, &d_[first + i * 8 * width], 8);
            note(type, t, swap_ ? __builtin_bswap64(tag) : tag);
          }
      } else {
        std::uint64_t v;
        for (std::uint64_t i = 0; i < m; ++i) {
          const std::size_t b = record("$Elements", done + i, n, "elements");
          bool ok = toks_.size() == width;
          for (std::size_t c = 0; ok && c < width; ++c)
            ok = count(c, v);
          if (!ok)
            fail("the element line '" + quote(b) + "' is not a tag and " + std::to_string(t.nodes) +
                     " node tag(s) (type " + std::to_string(type) + ")",
                 b);
          count(0, v);
          note(type, t, v);
        }
      }
      done += m;
    }
    if (done != n)
      fail("the $Elements section declares " + std::to_string(n) + " elements, but its " +
               std::to_string(blocks) + " block(s) hold " + std::to_string(done),
           p_);
    end("$Elements", "elements", n);
  }

  void physical_names() {
    const std::uint64_t n = header_count("$PhysicalNames", 0, 1);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::size_t b = record("$PhysicalNames", i, n, "names");
      long long dim, tag;
      if (toks_.size() < 3 || !integer(0, dim) || !integer(1, tag))
        fail("the physical name line '" + quote(b) +
                 "' is not a dimension, a tag and a quoted name",
             b);
    }
    end("$PhysicalNames", "names", n);
  }
};

} // namespace

MshFacts check_file(const std::string &path, const TypeInfo &types) {
  std::ifstream f(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return Reader(path, std::move(data), types).run();
}

} // namespace thinshell::msh_check
