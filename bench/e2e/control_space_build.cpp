// End-to-end timing of control-space construction on a real mesh's metric sources: INT and
// AVE builds (with and without gradation smoothing), leaves and bytes, batched query
// throughput, and an incremental update of 1000 sources against a full rebuild, in one run.
// All times are CPU seconds of the calling thread.
// Usage: bench_control_space_build [--skip-ave] [--only-queries-update] FILE
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"

namespace {

// Thread CPU time: the machine is shared, and wall time under load says little about the code.
// (Everything timed here runs on the calling thread.)
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};
double since(double t0) {
  return Clock::now() - t0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times control-space construction, queries and incremental updates"};
  std::string file;
  bool skip_ave = false;
  bool only_queries_update = false;
  app.add_option("file", file, "Mesh file")->required();
  app.add_flag("--skip-ave", skip_ave, "Do not time the AVE build (slow on large meshes)");
  app.add_flag("--only-queries-update", only_queries_update,
               "Time only the queries and the update against a rebuild (for profiling)");
  CLI11_PARSE(app, argc, argv);

  acsmesh::PreparedMesh prepared = acsmesh::prepare_mesh(acsmesh::read_mesh_file(file));
  auto so = acsmesh::SourceGenerationOptions::for_diagonal(prepared.diagonal);
  acsmesh::GeneratedSources g = acsmesh::generate_mesh_sources(prepared, so);
  const Eigen::AlignedBox3d bbox = acsmesh::bounding_box(prepared.mesh);
  acsmesh::ControlSpaceParameters cp;
  cp.h_min = so.sizing.h_min;
  cp.h_max = so.sizing.h_max;
  std::printf("%s: %zu faces, %zu sources\n", file.c_str(), prepared.mesh.n_faces(),
              g.sources.size());

  for (auto method : {acsmesh::BuildMethod::kIntersection, acsmesh::BuildMethod::kAverage}) {
    if (only_queries_update) break;
    if (skip_ave && method == acsmesh::BuildMethod::kAverage) continue;
    const char* name = method == acsmesh::BuildMethod::kIntersection ? "INT" : "AVE";
    acsmesh::OctreeControlSpace cs(bbox, cp);
    auto t0 = Clock::now();
    cs.build(g.sources, method);
    const double build = since(t0);
    t0 = Clock::now();
    cs.smooth();  // a second pass costs only the check: the field is already graded
    const double resmooth = since(t0);
    const auto st = cs.stats();
    std::printf(
        "%s build (incl. gradation): %.3f s; re-smoothing a graded field: %.3f s; "
        "%zu leaves, %zu nodes, depth %d, %.1f MB\n",
        name, build, resmooth, st.leaves, st.nodes, st.max_depth,
        static_cast<double>(st.bytes) / 1e6);
  }

  // Gradation alone: insert without smoothing, then smooth.
  if (!only_queries_update) {
    acsmesh::OctreeControlSpace cs(bbox, cp);
    auto t0 = Clock::now();
    cs.update(g.sources, false);
    const double insert = since(t0);
    t0 = Clock::now();
    auto report = cs.smooth();
    std::printf("INT insertion only: %.3f s; gradation smoothing: %.3f s (%zu nodes touched)\n",
                insert, since(t0), report.nodes_touched);
  }

  // Queries at points inside the box near the surface (the mesh vertices, shuffled).
  acsmesh::OctreeControlSpace cs(bbox, cp);
  cs.build(g.sources, acsmesh::BuildMethod::kIntersection);
  std::vector<Eigen::Vector3d> points;
  for (auto v : prepared.mesh.vertices()) {
    const auto& p = prepared.mesh.point(v);
    points.emplace_back(p[0], p[1], p[2]);
  }
  std::shuffle(points.begin(), points.end(), std::mt19937_64(1));
  std::vector<acsmesh::Metric> out(points.size());
  auto t0 = Clock::now();
  cs.metric_at(points, out);
  const double q = since(t0);
  std::printf("batched query: %zu points in %.3f s = %.2f M points/s (1 thread)\n", points.size(),
              q, static_cast<double>(points.size()) / q / 1e6);

  // Incremental update: 1000 finer sources at random surface points vs a full rebuild.
  std::mt19937_64 rng(7);
  std::vector<acsmesh::MetricSource> extra;
  for (int i = 0; i < 1000; ++i) {
    acsmesh::MetricSource s;
    s.position = points[rng() % points.size()];
    s.metric = acsmesh::Metric::isotropic(0.5 * cs.metric_at(s.position).sizes()(0));
    extra.push_back(s);
  }
  {
    acsmesh::OctreeControlSpace split_phases = cs.clone();
    t0 = Clock::now();
    const auto ins = split_phases.update(extra, false);
    const double t_ins = since(t0);
    std::printf(
        "update phases: insertion without smoothing %.4f s (%zu nodes changed, %zu splits)\n",
        t_ins, ins.nodes_changed, ins.leaves_split);
  }
  // Update vs a full rebuild from all sources (the old ones and the 1000 new ones).
  auto compare = [&](const char* what, const std::vector<acsmesh::MetricSource>& add) {
    acsmesh::OctreeControlSpace live = cs.clone();
    auto t = Clock::now();
    const auto report = live.update(add);
    const double update = since(t);
    std::vector<acsmesh::MetricSource> all = g.sources;
    all.insert(all.end(), add.begin(), add.end());
    acsmesh::OctreeControlSpace rebuilt(bbox, cp);
    t = Clock::now();
    rebuilt.build(all, acsmesh::BuildMethod::kIntersection);
    const double rebuild = since(t);
    std::printf(
        "update of 1000 sources, %s: %.4f s (%zu nodes changed, %zu touched, %zu splits); "
        "full rebuild: %.3f s; rebuild/update = %.1fx\n",
        what, update, report.nodes_changed, report.nodes_touched, report.leaves_split, rebuild,
        rebuild / update);
  };
  compare("isotropic at half the smallest size, random vertices", extra);

  // What an adaptive simulation asks for: the current field refined by a factor of 2, keeping
  // its anisotropy, where its error estimate is high — a region (the 1000 vertices nearest a
  // random one) or, as a harder case, 1000 vertices spread over the whole surface.
  auto refined = [&](std::vector<Eigen::Vector3d> at) {
    std::vector<acsmesh::MetricSource> s;
    for (const auto& p : at) {
      acsmesh::MetricSource m;
      m.position = p;
      m.metric = acsmesh::Metric::from_length_form(0.5 * cs.length_form_at(p));
      s.push_back(m);
    }
    return s;
  };
  {
    const Eigen::Vector3d c = points[rng() % points.size()];
    std::vector<Eigen::Vector3d> near = points;
    std::nth_element(near.begin(), near.begin() + 1000, near.end(),
                     [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                       return (a - c).squaredNorm() < (b - c).squaredNorm();
                     });
    near.resize(1000);
    compare("field refined x2 in a region (1000 nearest vertices)", refined(near));
  }
  {
    std::vector<Eigen::Vector3d> spread;
    for (int i = 0; i < 1000; ++i) spread.push_back(points[rng() % points.size()]);
    compare("field refined x2 at random vertices", refined(spread));
  }
  return 0;
}
