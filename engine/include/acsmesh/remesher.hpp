#pragma once
// Remeshing driven by the control space (paper §2 step 5): edge splits, collapses, flips and
// tangential smoothing measured in the metric, with every vertex kept on the reference
// geometry and features preserved (docs/remeshing.md).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "acsmesh/mesh_types.hpp"

namespace acsmesh {

class ControlSpace;
class ReferenceGeometry;
struct TriangulatedMesh;

struct RemeshParameters {
  double split_length = 1.5, split_length_boundary = 1.8;  // metric lengths (paper's code)
  double collapse_length = 0.68, collapse_length_boundary = 0.65;
  int max_passes = 10;  // outer iterations
  // Smoothing steps of the first pass and of each later pass: a third step a pass moved as
  // many vertices as the second for the same figures; one step in the later passes left a
  // needle between four corners that no cleanup operation could mend (plate_holes.STL).
  int first_pass_smoothing_steps = 1;
  int smoothing_steps = 2;
  double hausdorff_tolerance = 0;  // absolute distance; 0 = no guard beyond the projection
  double min_quality = 0.05;       // no operation creates a metric α below this unless it improves
  double max_normal_angle_degrees = 60;  // max angle of a triangle normal from the reference
  // A feature edge may cut its curve's input chain by at most this × D (the bounding-box
  // diagonal) when hausdorff_tolerance is 0, else by hausdorff_tolerance: collapses and smoothing
  // would otherwise cut sharp turns of boundaries that are not corners.
  double feature_chord_relative = 1e-3;
  // Most vertices the result may reach (0 = no cap). A split pass that would pass it throws
  // InputError(kTooLarge) before splitting: sizes far below the mesh's scale (a tiny h_max)
  // would otherwise grow the mesh up to 4x per pass until memory runs out.
  std::size_t max_vertices = 0;
  // Most vertices a region holds when the collapse sweep first collapses within regions, in
  // parallel (collapse_within_regions.cpp, decision 0008). A region holds an eighth of the live
  // vertices, at least 1 024 (or this cap when smaller) and at most this cap, and a mesh of
  // fewer than four regions is not cut; 0 turns it off. Not a parameter of the paper: the
  // benchmarks compare both.
  std::size_t collapse_region_vertices = 16384;

  // Throws InputError(kInvalidParameter, "remesh parameters", <field>) when inconsistent.
  void validate() const;
};

struct RemeshStats {
  std::size_t splits = 0, collapses = 0, flips = 0, smoothing_moves = 0, passes = 0;
  double seconds_split = 0, seconds_collapse = 0, seconds_flip = 0, seconds_smooth = 0;
};

struct RemeshResult {
  TriMesh mesh;                            // compacted (garbage collected), face normals updated
  std::vector<std::uint8_t> edge_flags;    // EdgeFlag bits per output edge (boundary/sharp kept)
  std::vector<std::uint8_t> vertex_flags;  // VertexFlag bits per output vertex (corners)
  RemeshStats stats;
};

// Thrown by remesh() when its progress callback returns false.
class RemeshCancelled : public std::runtime_error {
 public:
  RemeshCancelled() : std::runtime_error("remeshing cancelled") {}
};

// Remeshes `start` (the triangulated input the reference was built from) to the control
// space's metric. progress(fraction in [0,1]) is called between stages; when it returns false
// the call throws RemeshCancelled. Deterministic for any thread count.
RemeshResult remesh(const TriangulatedMesh& start, const ReferenceGeometry& reference,
                    const ControlSpace& cs, const RemeshParameters& p = {},
                    const std::function<bool(double)>& progress = {});
// The same, editing start.mesh in place instead of a copy of it (a large start mesh is not
// copied; start.mesh is left in an unspecified state). Same result.
RemeshResult remesh(TriangulatedMesh&& start, const ReferenceGeometry& reference,
                    const ControlSpace& cs, const RemeshParameters& p = {},
                    const std::function<bool(double)>& progress = {});

}  // namespace acsmesh
