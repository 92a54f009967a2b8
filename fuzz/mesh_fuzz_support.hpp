#pragma once
// Shared body of the mesh fuzz targets: parse bytes of one format with small limits, check the
// reader's output contract (indices in range, finite points, consistent face table), then run
// preprocessing (the validation the service runs on every upload). InputError is the expected
// outcome for bad bytes; anything else escapes and libFuzzer reports it. Header-only so that
// tests/unit/fuzz_regressions_test.cpp replays reproducers through exactly this code.

#include <OpenMesh/Core/System/omstream.hh>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/mesh_summary.hpp"
#include "acsmesh/polygon_soup.hpp"
#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh::fuzz {

// Small enough that one input stays in the millisecond range.
inline ReadLimits fuzz_read_limits() {
  ReadLimits l;
  l.max_vertices = 20'000;
  l.max_faces = 20'000;
  l.max_face_degree = 256;
  l.max_bytes = std::size_t{1} << 20;
  return l;
}

inline void quiet_openmesh() {
  omerr().disable();
  omlog().disable();
  omout().disable();
}

// What breaks the PolygonSoup contract a reader promises ("" = nothing).
inline const char* soup_problem(const PolygonSoup& soup, const ReadLimits& limits) {
  if (soup.face_start.empty() || soup.face_start.front() != 0) return "face_start[0] != 0";
  if (soup.face_start.back() != soup.corners.size()) return "face_start.back() != corners";
  if (soup.num_points() > limits.max_vertices) return "more points than max_vertices";
  if (soup.num_faces() > limits.max_faces) return "more faces than max_faces";
  for (std::size_t f = 0; f + 1 < soup.face_start.size(); ++f) {
    if (soup.face_start[f] > soup.face_start[f + 1]) return "face_start decreases";
    if (soup.face_start[f + 1] - soup.face_start[f] > limits.max_face_degree) {
      return "face above max_face_degree";
    }
  }
  for (std::uint32_t c : soup.corners) {
    if (c >= soup.points.size()) return "corner index out of range";
  }
  for (const auto& p : soup.points) {
    if (!p.allFinite()) return "non-finite point";
  }
  return "";
}

// Preprocessing and the summary the service reports; InputError (nothing usable) is fine.
inline void validate_soup(PolygonSoup soup) {
  try {
    const PreparedMesh prepared = prepare_mesh(std::move(soup));
    (void)summarize(prepared);
  } catch (const InputError&) {
  }
}

// One input, as the fuzz targets and the regression test (tests/unit/fuzz_regressions_test.cpp)
// run it; returns the contract violation found ("" = none). Crashes, UB and exceptions other
// than InputError are findings too, reported by the sanitizers or the test runner.
inline const char* run_mesh_input(MeshFormat format, std::string_view bytes) {
  const ReadLimits limits = fuzz_read_limits();
  (void)format_from_content(bytes);  // the sniffing the service does for unspecified formats
  PolygonSoup soup;
  try {
    soup = read_mesh_bytes(bytes, format, "fuzz", limits);
  } catch (const InputError&) {
    return "";
  }
  if (const char* why = soup_problem(soup, limits); *why != 0) return why;
  validate_soup(std::move(soup));
  return "";
}

inline int fuzz_mesh_bytes(MeshFormat format, const std::uint8_t* data, std::size_t size) {
  if (size > fuzz_read_limits().max_bytes) return -1;  // not added to the corpus
  const char* why = run_mesh_input(format, {reinterpret_cast<const char*>(data), size});
  if (*why != 0) __builtin_trap();  // a broken reader contract is a finding
  return 0;
}

}  // namespace acsmesh::fuzz
