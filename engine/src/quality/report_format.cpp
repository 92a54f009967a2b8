// The quality report as JSON (docs/quality.md) and as a short text summary.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "acsmesh/quality_report.hpp"

namespace acsmesh {
namespace {

// JSON has no infinity or NaN: such figures become null.
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json histogram_json(const Histogram& h) {
  nlohmann::json edges = nlohmann::json::array();
  for (double e : h.edges) edges.push_back(number(e));
  return {{"edges", edges}, {"counts", h.counts}};
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

std::string to_json(const QualityReport& r, int indent) {
  nlohmann::ordered_json j;
  j["vertices"] = r.vertices;
  j["triangles"] = r.triangles;
  j["edges"] = r.edges;
  j["boundary_edges"] = r.boundary_edges;
  j["closed_manifold"] = r.closed_manifold;
  j["degenerate_triangles"] = r.degenerate_triangles;
  j["inverted_triangles"] = r.inverted_triangles;
  if (r.has_metric) {
    j["metric_length"] = {{"min", number(r.metric_length_min)},
                          {"mean", number(r.metric_length_mean)},
                          {"max", number(r.metric_length_max)},
                          {"share_in_range", number(r.metric_length_share_in_range)},
                          {"histogram", histogram_json(r.metric_length_histogram)}};
  } else {
    j["metric_length"] = nullptr;
  }
  j["alpha"] = {{"in_metric", r.has_metric},
                {"min", number(r.alpha_min)},
                {"mean", number(r.alpha_mean)},
                {"histogram", histogram_json(r.alpha_histogram)}};
  j["angles"] = {{"min_degrees", number(r.min_angle_degrees)},
                 {"share_below_30", number(r.share_angles_below_30)}};
  j["hausdorff"] = {{"diagonal", number(r.diagonal)},
                    {"forward", number(r.hausdorff_forward)},
                    {"backward", number(r.hausdorff_backward)},
                    {"max", number(r.hausdorff)},
                    {"mean_forward", number(r.mean_distance_forward)},
                    {"mean_backward", number(r.mean_distance_backward)},
                    {"samples_forward", r.samples_forward},
                    {"samples_backward", r.samples_backward}};
  if (r.hausdorff_requested > 0) {
    j["hausdorff"]["requested"] = number(r.hausdorff_requested);
    j["hausdorff"]["within_requested"] = r.hausdorff_within_requested();
  } else {
    j["hausdorff"]["requested"] = nullptr;
    j["hausdorff"]["within_requested"] = nullptr;
  }
  j["features"] = {{"sharp_edges_input", r.sharp_edges_input},
                   {"sharp_edges_output_kept", r.sharp_edges_output_kept},
                   {"corners_input", r.corners_input},
                   {"corners_kept", r.corners_kept}};
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, seconds] : r.stage_seconds) stages[name] = number(seconds);
  j["stage_seconds"] = stages;
  return j.dump(indent);
}

std::string to_text(const QualityReport& r) {
  std::string s;
  s += "vertices " + std::to_string(r.vertices) + ", triangles " + std::to_string(r.triangles) +
       ", edges " + std::to_string(r.edges) + ", boundary edges " +
       std::to_string(r.boundary_edges) + (r.closed_manifold ? " (closed 2-manifold)\n" : "\n");
  s += "degenerate triangles " + std::to_string(r.degenerate_triangles) + ", inverted triangles " +
       std::to_string(r.inverted_triangles) + "\n";
  if (r.has_metric) {
    s += format("metric edge length min %.3f mean %.3f max %.3f", r.metric_length_min,
                r.metric_length_mean, r.metric_length_max) +
         format(", %.1f %% in [1/sqrt2, sqrt2]\n", 100 * r.metric_length_share_in_range);
  }
  s += std::string("alpha (") + (r.has_metric ? "metric" : "euclidean") + ")" +
       format(" min %.3f mean %.3f\n", r.alpha_min, r.alpha_mean);
  s += format("min angle %.2f deg, %.2f %% of angles below 30 deg\n", r.min_angle_degrees,
              100 * r.share_angles_below_30);
  s += format("hausdorff / D: forward %.3e backward %.3e max %.3e", r.hausdorff_forward,
              r.hausdorff_backward, r.hausdorff) +
       " (" + std::to_string(r.samples_forward) + " / " + std::to_string(r.samples_backward) +
       " samples)";
  if (r.hausdorff_requested > 0) {
    s += format(", requested %.3e: ", r.hausdorff_requested) +
         (r.hausdorff_within_requested() ? "within" : "NOT within");
  }
  s += "\n";
  s += format("mean distance / D: forward %.3e backward %.3e\n", r.mean_distance_forward,
              r.mean_distance_backward);
  if (r.sharp_edges_input || r.corners_input) {
    s += "features: sharp edges " + std::to_string(r.sharp_edges_output_kept) + " / " +
         std::to_string(r.sharp_edges_input) + " kept, corners " + std::to_string(r.corners_kept) +
         " / " + std::to_string(r.corners_input) + " kept\n";
  }
  for (const auto& [name, seconds] : r.stage_seconds) {
    s += name + format(" %.3f s\n", seconds);
  }
  return s;
}

}  // namespace acsmesh
