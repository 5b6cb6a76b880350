// Reading thinshell's options (private to the case layer): one section of the options database
// (PetscOptionsBegin ... End, a heading of -help) at a time, each option published to -help with
// its default and checked where it is read. A value that does not parse, or fails the check
// beside it, is a user error that names the option, the value and what would be valid.
#pragma once

#include "thinshell/case/case.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace thinshell {

/// The shortest text of v that -help shows as a default (%g).
std::string fmt(double v);
std::string trim(const std::string &s);
bool parse_double(const std::string &s, double &v);

/// A range check of a real option: `valid(v)`, else the error "option NAME: WHAT, got V".
struct RealCheck {
  std::function<bool(double)> valid;
  const char *what = nullptr; ///< e.g. "Young's modulus must be positive"
  static RealCheck any() { return {}; }
  static RealCheck positive(const char *what) {
    return {[](double v) { return v > 0; }, what};
  }
  static RealCheck non_negative(const char *what) {
    return {[](double v) { return v >= 0; }, what};
  }
};

class OptionReader {
public:
  OptionReader(PetscOptionItems *items, MPI_Comm comm) : items_(items), comm_(comm) {}
  MPI_Comm comm() const { return comm_; }

  /// A string (set: whether it was given; may be null).
  PetscErrorCode string(const char *name, const char *help, const std::string &def,
                        std::string &value, PetscBool *set = nullptr);
  /// A finite real, checked by `check` when given.
  PetscErrorCode real(const char *name, const char *help, double &value,
                      const RealCheck &check = RealCheck::any(), PetscBool *set = nullptr);
  /// An integer >= min_value.
  PetscErrorCode integer(const char *name, const char *help, int &value, int min_value);
  /// true, false, yes, no, on, off, 1, 0 (any case), or the bare option (true).
  PetscErrorCode boolean(const char *name, const char *help, bool &value);
  /// A PETSc boolean flag (PetscOptionsBool: the bare option is true).
  PetscErrorCode flag(const char *name, const char *help, bool &value);
  /// Three comma-separated numbers.
  PetscErrorCode vec3(const char *name, const char *help, Vec3 &value, PetscBool *set = nullptr);
  /// A comma-separated list of names.
  PetscErrorCode list(const char *name, const char *help, std::vector<std::string> &value);
  /// For each group G of `groups` (named by the list option `list`, e.g. -load_force), the
  /// required vector option `list`_G (e.g. -load_force_G fx,fy,fz).
  PetscErrorCode group_vec3(const char *list, const std::vector<std::string> &groups,
                            const char *help, const char *components,
                            std::vector<std::pair<std::string, Vec3>> &out);
  /// One of named values; -help lists them.
  template <class E>
  PetscErrorCode choice(const char *name, const char *help,
                        const std::vector<std::pair<const char *, E>> &choices, E &value);

private:
  PetscOptionItems *items_;
  MPI_Comm comm_;
};

template <class E>
PetscErrorCode OptionReader::choice(const char *name, const char *help,
                                    const std::vector<std::pair<const char *, E>> &choices,
                                    E &value) {
  std::string def, known, s;
  PetscBool set;
  PetscFunctionBeginUser;
  for (const auto &c : choices) {
    if (c.second == value) def = c.first;
    known += (known.empty() ? "" : ", ") + std::string(c.first);
  }
  const std::string text = std::string(help) + " (" + known + ")";
  PetscCall(string(name, text.c_str(), def, s, &set));
  if (set) {
    bool found = false;
    for (const auto &c : choices)
      if (trim(s) == c.first) {
        value = c.second;
        found = true;
      }
    PetscCheck(found, comm_, PETSC_ERR_USER_INPUT, "option %s: unknown value '%s'; known: %s", name,
               s.c_str(), known.c_str());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/// Run `read(o)` inside one section of the options database titled `title`.
template <class F> PetscErrorCode options_section(MPI_Comm comm, const char *title, F &&read) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, nullptr, title, "thinshell");
  OptionReader o(PetscOptionsObject, comm);
  PetscCall(read(o));
  PetscOptionsEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
