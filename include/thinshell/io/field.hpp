// A named result field of one load step, as the writer takes it: one entry per field, whatever
// module computed it (docs/guide/architecture.md: derived results are computed where the data
// lives and written through one field interface).
#pragma once

#include <string>
#include <vector>

namespace thinshell {

/// Where a field's values live: one per vertex (the rank's owned vertices, in local order) or one
/// per triangle (the rank's triangles, in LocalMesh::tri order).
enum class FieldCenter { Node, Cell };

/// Scalar (1 value per item), Vector (3) or Tensor (9, a 3 x 3 matrix row by row). Written to
/// solution.h5 as n, n x 3 or n x 3 x 3 and to solution.xdmf as AttributeType Scalar, Vector or
/// Tensor (ParaView reads the 9 components of a Tensor as a 3 x 3 tensor).
enum class FieldType { Scalar, Vector, Tensor };

struct Field {
  std::string name; ///< dataset /steps/<k>/<name> and the XDMF attribute's Name
  FieldCenter center = FieldCenter::Cell;
  FieldType type = FieldType::Scalar;
  std::vector<double> values; ///< components() per item, items in the rank's local order
  bool probe = false;         ///< a Cell field that every probe reports (summary.json) too

  int components() const {
    return type == FieldType::Scalar ? 1 : type == FieldType::Vector ? 3 : 9;
  }
};

/// A field's values at each triangle's three corners (a recovered field,
/// src/assembly/recovery.cpp): 3 x components() values per triangle of the rank, corner k at the
/// triangle's vertex k. Where regions meet (surface groups: sections, junctions) a vertex has one
/// value per region; each triangle's corner holds its own region's. Probes interpolate it on their
/// triangle.
struct CornerField {
  std::string name;
  FieldType type = FieldType::Tensor;
  std::vector<double> values;
  int components() const {
    return type == FieldType::Scalar ? 1 : type == FieldType::Vector ? 3 : 9;
  }
};

inline const char *to_string(FieldCenter c) {
  return c == FieldCenter::Node ? "Node" : "Cell";
}
inline const char *to_string(FieldType t) {
  return t == FieldType::Scalar ? "Scalar" : t == FieldType::Vector ? "Vector" : "Tensor";
}

} // namespace thinshell
