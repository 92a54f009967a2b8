#include "acsmesh/table1_evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "acsmesh/analytic_sources.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"
#include "acsmesh/t1_mesh_generator.hpp"

namespace acsmesh {

namespace {

constexpr std::array<double, 4> kBucketEdges = {0.5, 1.0, 2.0, 4.0};

void add(DeltaStatistics& s, double delta, bool first) {
  s.min = first ? delta : std::min(s.min, delta);
  s.max = first ? delta : std::max(s.max, delta);
  std::size_t b = 0;
  while (b < kBucketEdges.size() && delta >= kBucketEdges[b]) ++b;
  ++s.buckets[b];
}

}  // namespace

Table1Result evaluate_table1(const Table1Options& options) {
  Table1Result result;
  PreparedMesh prepared = prepare_mesh(generate_t1_mesh({.seed = options.seed}));
  result.vertices = prepared.mesh.n_vertices();
  result.faces = prepared.mesh.n_faces();
  const double d = prepared.diagonal;

  // Sources: "0", "01", "012" from the mesh; "F" analytic at the same points as "0".
  SourceGenerationOptions so = SourceGenerationOptions::for_diagonal(d);
  so.reuse_checks = options.reuse_checks;
  so.thinning = 0.0;  // the paper's "0": a fit for every face
  so.threads = options.threads;
  std::map<std::string, std::vector<MetricSource>> sets;
  for (ReuseMode mode : {ReuseMode::kFaceOnly, ReuseMode::kFirstRing, ReuseMode::kTwoRings}) {
    so.reuse = mode;
    GeneratedSources g = generate_mesh_sources(prepared, so);
    result.source_sets.push_back({to_string(mode), g.sources.size(), g.stats.fits});
    sets[to_string(mode)] = std::move(g.sources);
  }
  {
    std::vector<Eigen::Vector3d> at;
    for (const auto& s : sets["0"]) at.push_back(s.position);
    auto surface = make_t1_surface();
    sets["F"] = analytic_sources(*surface, at, so.sizing);
    result.source_sets.insert(result.source_sets.begin(), {"F", at.size(), 0});
  }

  const Eigen::AlignedBox3d bbox = bounding_box(prepared.mesh);
  ControlSpaceParameters cp;
  cp.h_min = so.sizing.h_min;
  cp.h_max = so.sizing.h_max;
  std::map<std::string, std::unique_ptr<OctreeControlSpace>> spaces;
  for (BuildMethod method : {BuildMethod::kIntersection, BuildMethod::kAverage}) {
    const std::string prefix = method == BuildMethod::kIntersection ? "INT-" : "AVE-";
    for (const char* set : {"F", "0", "01", "012"}) {
      auto cs = std::make_unique<OctreeControlSpace>(bbox, cp);
      const auto t0 = std::chrono::steady_clock::now();
      cs->build(sets[set], method);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const ControlSpaceStats st = cs->stats();
      result.control_spaces.push_back({prefix + set, st.leaves, st.nodes, st.max_depth, seconds});
      spaces[prefix + set] = std::move(cs);
    }
  }

  std::vector<Eigen::Vector3d> vertices;
  for (auto v : prepared.mesh.vertices()) {
    const auto& p = prepared.mesh.point(v);
    vertices.emplace_back(p[0], p[1], p[2]);
  }
  const std::array<std::pair<const char*, const char*>, 7> pairs = {{{"INT-F", "AVE-F"},
                                                                     {"INT-F", "INT-0"},
                                                                     {"INT-F", "INT-01"},
                                                                     {"INT-F", "INT-012"},
                                                                     {"AVE-F", "AVE-0"},
                                                                     {"AVE-F", "AVE-01"},
                                                                     {"AVE-F", "AVE-012"}}};
  std::vector<Metric> a(vertices.size()), b(vertices.size());
  for (const auto& [first, second] : pairs) {
    spaces[first]->metric_at(vertices, a);
    spaces[second]->metric_at(vertices, b);
    Table1Row row{first, second, {}, {}};
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      add(row.on_length_form, nonconformity_length_form(a[i], b[i]), i == 0);
      add(row.on_tensor, nonconformity_tensor(a[i], b[i]), i == 0);
    }
    result.rows.push_back(row);
  }
  return result;
}

std::string to_text(const Table1Result& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "T1: %zu vertices, %zu faces\n", r.vertices, r.faces);
  out += line;
  for (const auto& s : r.source_sets) {
    std::snprintf(line, sizeof line, "sources %-4s %7zu sources, %7zu fits\n", s.name.c_str(),
                  s.sources, s.fits);
    out += line;
  }
  for (const auto& c : r.control_spaces) {
    std::snprintf(line, sizeof line, "%-8s %7zu leaves %8zu nodes depth %2d  %.3f s\n",
                  c.name.c_str(), c.leaves, c.nodes, c.depth, c.build_seconds);
    out += line;
  }
  for (int form = 0; form < 2; ++form) {
    out += form == 0 ? "\nTable 1, delta on the length form T (as the authors' code):\n"
                     : "\nThe same pairs, delta on the tensor M (the paper's eq. 6-7):\n";
    out +=
        "ACS1     ACS2     delta_min  delta_max   [0,0.5)  [0.5,1)    [1,2)    [2,4) "
        " [4,inf)\n";
    for (const auto& row : r.rows) {
      const DeltaStatistics& s = form == 0 ? row.on_length_form : row.on_tensor;
      std::snprintf(line, sizeof line, "%-8s %-8s %9.2g  %9.3g  %8zu %8zu %8zu %8zu %8zu\n",
                    row.first.c_str(), row.second.c_str(), s.min, s.max, s.buckets[0], s.buckets[1],
                    s.buckets[2], s.buckets[3], s.buckets[4]);
      out += line;
    }
  }
  return out;
}

std::string to_json(const Table1Result& r, int indent) {
  nlohmann::ordered_json j;
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  for (const auto& s : r.source_sets) {
    j["source_sets"].push_back({{"name", s.name}, {"sources", s.sources}, {"fits", s.fits}});
  }
  for (const auto& c : r.control_spaces) {
    j["control_spaces"].push_back({{"name", c.name},
                                   {"leaves", c.leaves},
                                   {"nodes", c.nodes},
                                   {"depth", c.depth},
                                   {"build_seconds", c.build_seconds}});
  }
  auto stats = [](const DeltaStatistics& s) {
    return nlohmann::ordered_json{{"min", s.min}, {"max", s.max}, {"buckets", s.buckets}};
  };
  for (const auto& row : r.rows) {
    j["rows"].push_back({{"acs1", row.first},
                         {"acs2", row.second},
                         {"delta_length_form", stats(row.on_length_form)},
                         {"delta_tensor", stats(row.on_tensor)}});
  }
  return j.dump(indent);
}

}  // namespace acsmesh
