// The text formats of the writer's output: summary.json and solution.xdmf (src/io/
// text_formats.cpp), and a field's dataset shape. Internal to the io layer.
#pragma once

#include "thinshell/io/output.hpp"

#include <hdf5.h>
#include <petscsys.h>

#include <string>
#include <vector>

namespace thinshell::io_detail {

/// The shape of a field's dataset: n, n x 3 or n x 3 x 3 (n items).
std::vector<hsize_t> field_shape(const Field &f, hsize_t n);

/// summary.json's text.
std::string summary_json(const SummaryInfo &info, const std::vector<StepRecord> &steps,
                         int steps_written);

/// solution.xdmf's text: the rest mesh, the steps' grids (fields[k]: the fields of step k, their
/// names, centers and types; no values needed) and the buckling modes.
std::string xdmf_text(PetscInt nv, PetscInt nt, const std::vector<double> &load_factors,
                      const std::vector<std::vector<Field>> &fields = {}, int modes = 0);

} // namespace thinshell::io_detail
