// The structure of a .msh file, checked before gmsh reads it (mesh/gmsh_reader.cpp). gmsh's
// readers trust the counts a file declares: a $Nodes or $Elements count one off, a block
// claiming more records than follow, or a binary count of 2^60 corrupt its heap (an abort or a
// hang) or exhaust the memory. Internal to the mesh layer.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace thinshell::msh_check {

/// The nodes and the dimension of a gmsh element type; nodes 0 for a type gmsh does not know.
struct ElementType {
  int nodes = 0;
  int dim = 0;
};
using TypeInfo = std::function<ElementType(int type)>;

/// What the check learned of the file's elements.
struct MshFacts {
  /// The 2-D elements that are not 3-node triangles, by gmsh element type: their tags. gmsh's
  /// API reports the elements of an entity by family (triangles, quadrangles) with the type of
  /// the first one, so a 6-node triangle among 3-node ones is otherwise never seen.
  std::map<int, std::vector<std::size_t>> other_surface_elements;
};

/// Throws MeshError ("cannot read mesh 'path': ... at line L (is the file truncated or
/// corrupt?)") when a section of a format 2 or 4.1 file, ASCII or binary, does not hold what
/// its counts declare, or holds malformed records. Other format versions pass unchecked (gmsh
/// rejects the ones it does not read).
MshFacts check_file(const std::string &path, const TypeInfo &types);

} // namespace thinshell::msh_check
