// The option readers (src/case/options.hpp): each publishes its option to -help through
// PetscOptionsString and parses the value itself, so that a malformed value names its option.
#include "options.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace thinshell {

std::string trim(const std::string &s) {
  const auto b = s.find_first_not_of(" \t\n\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\n\r");
  return s.substr(b, e - b + 1);
}

namespace {

std::vector<std::string> split_list(const std::string &s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!trim(item).empty()) out.push_back(trim(item));
  return out;
}

} // namespace

bool parse_double(const std::string &s, double &v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  errno = 0;
  char *end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end && *end == '\0' && errno != ERANGE && std::isfinite(v);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

namespace {

// A value for a message: control characters as \n, \t or \xNN, at most 80 characters.
std::string escaped(const char *v) {
  std::string s;
  for (const char *c = v; *c && s.size() < 80; ++c) {
    const auto u = static_cast<unsigned char>(*c);
    if (u == '\n')
      s += "\\n";
    else if (u == '\t')
      s += "\\t";
    else if (u < 32 || u == 127) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      s += hex;
    } else
      s += *c;
  }
  return s + (std::strlen(v) > 80 ? "..." : "");
}

} // namespace

PetscErrorCode OptionReader::string(const char *name, const char *help, const std::string &def,
                                    std::string &value, PetscBool *set) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscOptionItems *PetscOptionsObject = items_;
  PetscFunctionBeginUser;
  // The value whole (PetscOptionsString below cuts it at the buffer's size): every thinshell
  // option is a line of text, so a control character but a tab (a newline from a YAML "\n") is
  // an error that shows it, and so is a value longer than the buffer.
  const char *raw = nullptr;
  PetscBool given = PETSC_FALSE;
  PetscCall(PetscOptionsFindPair(nullptr, nullptr, name, &raw, &given));
  if (given && raw) {
    const std::size_t n = std::strlen(raw);
    PetscCheck(n < sizeof buf, comm_, PETSC_ERR_USER_INPUT,
               "option %s: the value is %zu characters long, more than the %zu thinshell reads "
               "('%s')",
               name, n, sizeof buf - 1, escaped(raw).c_str());
    for (std::size_t i = 0; i < n; ++i) {
      const auto u = static_cast<unsigned char>(raw[i]);
      PetscCheck((u >= 32 && u != 127) || u == '\t', comm_, PETSC_ERR_USER_INPUT,
                 "option %s: the value holds a control character (\\x%02x) at position %zu: "
                 "'%s'; values are one line of text",
                 name, u, i + 1, escaped(raw).c_str());
    }
  }
  PetscCall(PetscStrncpy(buf, def.c_str(), sizeof buf));
  PetscCall(PetscOptionsString(name, help, "thinshell", buf, buf, sizeof buf, set));
  value = buf;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::real(const char *name, const char *help, double &value,
                                  const RealCheck &check, PetscBool *was_set) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(string(name, help, fmt(value), s, &set));
  if (set) {
    double v;
    PetscCheck(parse_double(s, v), comm_, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a number (expected a finite real such as 0.25 or 1e6)", name,
               s.c_str());
    value = v;
  }
  PetscCheck(!check.valid || check.valid(value), comm_, PETSC_ERR_USER_INPUT,
             "option %s: %s, got %s", name, check.what, fmt(value).c_str());
  if (was_set) *was_set = set;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::boolean(const char *name, const char *help, bool &value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(string(name, help, value ? "true" : "false", s, &set));
  if (set) {
    std::string l;
    for (char ch : s)
      l += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const bool t = l.empty() || l == "true" || l == "yes" || l == "on" || l == "1";
    const bool f = l == "false" || l == "no" || l == "off" || l == "0";
    PetscCheck(t || f, comm_, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a boolean (expected true or false)", name, s.c_str());
    value = t;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::flag(const char *name, const char *help, bool &value) {
  PetscBool v = value ? PETSC_TRUE : PETSC_FALSE;
  PetscOptionItems *PetscOptionsObject = items_;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsBool(name, help, "thinshell", v, &v, nullptr));
  value = v;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::integer(const char *name, const char *help, int &value,
                                     int min_value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(string(name, help, std::to_string(value), s, &set));
  if (set) {
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(trim(s).c_str(), &end, 10);
    PetscCheck(!trim(s).empty() && end && *end == '\0' && errno == 0 && v >= min_value &&
                   v < 1000000000L,
               comm_, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a valid value (expected an integer >= %d)", name, s.c_str(),
               min_value);
    value = static_cast<int>(v);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::vec3(const char *name, const char *help, Vec3 &value,
                                  PetscBool *was_set) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(string(name, help, fmt(value[0]) + "," + fmt(value[1]) + "," + fmt(value[2]), s, &set));
  if (set) {
    std::vector<std::string> parts = split_list(s);
    bool ok = parts.size() == 3;
    for (int d = 0; ok && d < 3; ++d)
      ok = parse_double(parts[d], value[d]);
    PetscCheck(ok, comm_, PETSC_ERR_USER_INPUT,
               "option %s: '%s' is not a vector (expected three comma-separated numbers x,y,z)",
               name, s.c_str());
  }
  if (was_set) *was_set = set;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::group_vec3(const char *list, const std::vector<std::string> &groups,
                                        const char *help, const char *components,
                                        std::vector<std::pair<std::string, Vec3>> &out) {
  PetscFunctionBeginUser;
  out.clear();
  for (const auto &g : groups) {
    Vec3 v{0, 0, 0};
    PetscBool set;
    const std::string name = std::string(list) + "_" + g;
    PetscCall(vec3(name.c_str(), help, v, &set));
    PetscCheck(set, comm_, PETSC_ERR_USER_INPUT, "option %s names group '%s' but %s %s is missing",
               list, g.c_str(), name.c_str(), components);
    out.emplace_back(g, v);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionReader::list(const char *name, const char *help,
                                  std::vector<std::string> &value) {
  std::string s;
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(string(name, help, "", s, &set));
  value = split_list(s);
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
