#include "acsmesh/control_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "acsmesh/input_error.hpp"
#include "acsmesh/metric_gradation.hpp"

namespace acsmesh {

namespace {

constexpr const char* kParams = "control space parameters";

[[noreturn]] void bad_parameter(const char* field, const std::string& why) {
  throw InputError(InputError::Kind::kInvalidParameter, kParams, field, why);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void ControlSpaceParameters::validate() const {
  if (!std::isfinite(h_max) || !(h_max > 0.0)) {
    bad_parameter("h_max", "must be finite and > 0, got " + num(h_max));
  }
  if (!std::isfinite(h_min) || !(h_min > 0.0) || !(h_min <= h_max)) {
    bad_parameter("h_min",
                  "must satisfy 0 < h_min <= h_max = " + num(h_max) + ", got " + num(h_min));
  }
  if (!std::isfinite(beta) || !(beta > 1.0)) {
    bad_parameter("beta", "gradation ratio must be finite and > 1, got " + num(beta));
  }
  if (!std::isfinite(split_delta) || !(split_delta > 0.0)) {
    bad_parameter("split_delta", "must be finite and > 0, got " + num(split_delta));
  }
  if (!std::isfinite(split_length) || !(split_length > 0.0)) {
    bad_parameter("split_length", "must be finite and > 0, got " + num(split_length));
  }
  if (max_depth < 0 || max_depth > 15) {
    bad_parameter("max_depth",
                  "must be in [0, 15] (21-bit lattice), got " + std::to_string(max_depth));
  }
  if (root_cells < 1 || root_cells > 32 * 32 * 32) {
    bad_parameter("root_cells", "must be in [1, 32768], got " + std::to_string(root_cells));
  }
  if (!std::isfinite(box_margin) || !(box_margin >= 0.0) || box_margin > 1.0) {
    bad_parameter("box_margin", "must be in [0, 1], got " + num(box_margin));
  }
  if (!std::isfinite(merge_distance) || !(merge_distance > 0.0)) {
    bad_parameter("merge_distance", "must be finite and > 0, got " + num(merge_distance));
  }
  if (gradation != GradationMode::kSegments && gradation != GradationMode::kEdges) {
    bad_parameter("gradation", "unknown gradation mode");
  }
}

Eigen::AlignedBox3d control_space_box(const Eigen::AlignedBox3d& bbox, double margin) {
  if (bbox.isEmpty() || !bbox.min().allFinite() || !bbox.max().allFinite()) {
    throw InputError(InputError::Kind::kInvalidParameter, "control space", "box",
                     "bounding box is empty or not finite");
  }
  const double diag = bbox.diagonal().norm();
  if (!(diag > 0.0) || !std::isfinite(diag)) {
    throw InputError(InputError::Kind::kInvalidParameter, "control space", "box",
                     "bounding box has zero or infinite diagonal");
  }
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(margin * diag);
  return Eigen::AlignedBox3d(bbox.min() - pad, bbox.max() + pad);
}

void validate_sources(std::span<const MetricSource> sources, const Eigen::AlignedBox3d& box) {
  const double diag = box.diagonal().norm();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const MetricSource& s = sources[i];
    const auto where = [i] { return "source " + std::to_string(i); };
    if (!s.position.allFinite()) {
      throw InputError(InputError::Kind::kNonFinite, "metric sources", where(),
                       "position has a NaN or infinite coordinate");
    }
    if (!s.metric.length_form().allFinite()) {
      throw InputError(InputError::Kind::kNonFinite, "metric sources", where(),
                       "metric has a NaN or infinite entry");
    }
    const std::string why = s.metric.problem();
    if (!why.empty()) {
      throw InputError(InputError::Kind::kInvalidParameter, "metric sources", where(),
                       "metric is not a valid length form: " + why);
    }
    const double out = box.exteriorDistance(s.position);
    if (out > diag) {
      std::ostringstream m;
      m << "position (" << s.position.x() << ", " << s.position.y() << ", " << s.position.z()
        << ") lies " << out << " outside the control-space box, more than its diagonal " << diag;
      throw InputError(InputError::Kind::kInvalidParameter, "metric sources", where(), m.str());
    }
  }
}

double edge_gradation_ratio(const ControlSpaceParameters& p) {
  if (p.gradation == GradationMode::kEdges) return p.beta;
  return std::exp(std::log(p.beta) / std::sqrt(3.0));
}

double edge_log_ratio_from(const ControlSpaceParameters& p, double edge_beta,
                           const Eigen::Matrix3d& t, const Eigen::Matrix3d& t_inv) {
  const double lb = std::log(edge_beta);
  if (p.gradation == GradationMode::kEdges) return lb;
  // The √3 already in edge_beta is κ of an isotropic metric; never relax below it.
  return lb * std::min(1.0, std::sqrt(3.0) / axis_gradation_factor(t, t_inv));
}

}  // namespace acsmesh
