// The registry of bending models: to add one, write its file (its terms, description and advice
// rules, as hinge_bending.cpp or midedge_bending.cpp do: docs/guide/architecture.md) and add its
// entry function's declaration and its line here.
#include "thinshell/model/bending.hpp"

namespace thinshell {

// Each model's entry, defined in the model's file.
BendingModelInfo hinge_bending_model();   // hinge_bending.cpp
BendingModelInfo midedge_bending_model(); // midedge_bending.cpp
BendingModelInfo morley_bending_model();  // midedge_bending.cpp

const std::vector<BendingModelInfo> &bending_models() {
  static const std::vector<BendingModelInfo> models = {
      hinge_bending_model(),
      midedge_bending_model(),
      morley_bending_model(),
      {"none", "membrane only", false, false, 2.0, nullptr, nullptr},
  };
  return models;
}

const BendingModelInfo &bending_model(const std::string &name) {
  for (const auto &b : bending_models())
    if (name == b.name) return b;
  return bending_models().back();
}

std::vector<OptionChoice> bending_model_choices() {
  std::vector<OptionChoice> out;
  for (const auto &b : bending_models())
    out.push_back({b.name, b.description});
  return out;
}

} // namespace thinshell
