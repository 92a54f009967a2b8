#pragma once
// Reproduction of the paper's Table 1 (§5): control spaces built from analytic ("F") and
// estimated ("0", "01", "012") metric sources on the T1 model by INT and AVE, compared pairwise
// by the non-conformity δ at every vertex of T1.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace acsmesh {

struct Table1Options {
  std::uint64_t seed = 1;  // T1 generator seed
  bool reuse_checks = true;
  int threads = 0;
};

// δ statistics of one pair, with the paper's buckets [0,0.5) [0.5,1) [1,2) [2,4) [4,∞).
struct DeltaStatistics {
  double min = 0.0, max = 0.0;
  std::array<std::size_t, 5> buckets{};
};

struct Table1Row {
  std::string first, second;  // e.g. "INT-F", "AVE-0"
  DeltaStatistics on_length_form;  // δ on T (the authors' code, comparable to the paper)
  DeltaStatistics on_tensor;       // δ on M (the paper's formula)
};

struct Table1SourceSet {
  std::string name;  // "F", "0", "01", "012"
  std::size_t sources = 0;
  std::size_t fits = 0;
};

struct Table1ControlSpace {
  std::string name;  // "INT-F", ...
  std::size_t leaves = 0, nodes = 0;
  int depth = 0;
  double build_seconds = 0.0;
};

struct Table1Result {
  std::size_t vertices = 0, faces = 0;
  std::vector<Table1SourceSet> source_sets;
  std::vector<Table1ControlSpace> control_spaces;
  std::vector<Table1Row> rows;  // the paper's seven pairs, in its order
};

Table1Result evaluate_table1(const Table1Options& options = {});

// The paper's layout (δ on T), then the same rows with δ on M.
std::string to_text(const Table1Result& result);
std::string to_json(const Table1Result& result, int indent = 2);

}  // namespace acsmesh
