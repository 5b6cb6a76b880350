// A distributed problem (mesh, case, model, assembler) built from an options string, for the
// assembly and solver tests (test_jacobian, test_near_null_space).
#pragma once

#include "thinshell/assembly/assembler.hpp"
#include "thinshell/case/case.hpp"
#include "thinshell/model/bending.hpp"

#include <gtest/gtest.h>

#include <string>

namespace thinshell::testing {

struct Problem {
  LocalMesh mesh;
  Case c;
  Model model;
  Assembler assembler;
};

// Build a problem from an options string (the options database is cleared first).
inline void build(Problem &p, const std::string &options) {
  ASSERT_EQ(PetscOptionsClear(nullptr), 0);
  ASSERT_EQ(PetscOptionsInsertString(nullptr, options.c_str()), 0);
  ASSERT_EQ(read_case(PETSC_COMM_WORLD, "", 0, nullptr, bending_model_choices(), p.c), 0);
  const BendingModelInfo &bm = bending_model(p.c.model.bending);
  ASSERT_EQ(load_local_mesh(PETSC_COMM_WORLD, p.c.mesh.file, {p.c.mesh.size}, p.c.mesh.partition,
                            p.mesh, bm.flaps, bm.edges),
            0);
  ASSERT_EQ(p.model.setup(p.c, p.mesh), 0);
  ASSERT_EQ(p.assembler.setup(p.model), 0);
}

} // namespace thinshell::testing
