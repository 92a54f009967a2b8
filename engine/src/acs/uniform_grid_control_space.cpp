// UniformGridControlSpace: the simple oracle. Everything here is written for clarity, not
// speed, and shares no code with the octree beyond the metric operations.

#include "acsmesh/uniform_grid_control_space.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>

#include "acsmesh/input_error.hpp"
#include "acsmesh/metric_clamp.hpp"
#include "acsmesh/metric_gradation.hpp"
#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_interpolation.hpp"

namespace acsmesh {

UniformGridControlSpace::UniformGridControlSpace(const Eigen::AlignedBox3d& bbox,
                                                 const ControlSpaceParameters& params,
                                                 int resolution)
    : params_(params), n_(resolution) {
  params_.validate();
  if (resolution < 2 || resolution > 512) {
    throw InputError(InputError::Kind::kInvalidParameter, "uniform grid control space",
                     "resolution", "must be in [2, 512], got " + std::to_string(resolution));
  }
  box_ = control_space_box(bbox, params_.box_margin);
  step_ = box_.sizes() / (n_ - 1);
  reset();
}

void UniformGridControlSpace::reset() {
  t_.assign(std::size_t(n_) * n_ * n_, params_.h_max * Eigen::Matrix3d::Identity());
}

Eigen::Vector3d UniformGridControlSpace::node_position(std::size_t node) const {
  const int i = static_cast<int>(node % n_);
  const int j = static_cast<int>((node / n_) % n_);
  const int k = static_cast<int>(node / (std::size_t(n_) * n_));
  return box_.min() + Eigen::Vector3d(i, j, k).cwiseProduct(step_);
}

void UniformGridControlSpace::cell_of(const Eigen::Vector3d& p, int c[3], double u[3]) const {
  for (int a = 0; a < 3; ++a) {
    double x = (p(a) - box_.min()(a)) / step_(a);
    if (!(x > 0.0)) x = 0.0;
    if (x > n_ - 1) x = n_ - 1;
    c[a] = std::min(static_cast<int>(x), n_ - 2);
    u[a] = x - c[a];
  }
}

Metric UniformGridControlSpace::metric_at(const Eigen::Vector3d& p,
                                          InterpolationMode mode) const {
  int c[3];
  double u[3];
  cell_of(p, c, u);
  std::array<Metric, 8> m;
  std::array<double, 8> w;
  for (int i = 0; i < 8; ++i) {
    const int di = i & 1, dj = (i >> 1) & 1, dk = (i >> 2) & 1;
    m[i] = Metric::from_length_form(t_[id(c[0] + di, c[1] + dj, c[2] + dk)]);
    w[i] = (di ? u[0] : 1 - u[0]) * (dj ? u[1] : 1 - u[1]) * (dk ? u[2] : 1 - u[2]);
  }
  double sum = 0.0;
  for (double x : w) sum += x;
  for (double& x : w) x /= sum;
  return mode == InterpolationMode::kLogEuclidean ? interpolate_log_euclidean(m, w)
                                                  : interpolate_linear(m, w);
}

void UniformGridControlSpace::metric_at(std::span<const Eigen::Vector3d> p,
                                        std::span<Metric> out, InterpolationMode mode) const {
  if (p.size() != out.size()) {
    throw std::invalid_argument("UniformGridControlSpace::metric_at: size mismatch");
  }
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = metric_at(p[i], mode);
}

void UniformGridControlSpace::intersect_source(const MetricSource& s,
                                               std::vector<std::size_t>& changed) {
  const Metric ms = clamp_sizes(s.metric, params_.h_min, params_.h_max);
  int c[3];
  double u[3];
  cell_of(s.position, c, u);
  for (int i = 0; i < 8; ++i) {
    const std::size_t n = id(c[0] + (i & 1), c[1] + ((i >> 1) & 1), c[2] + ((i >> 2) & 1));
    const Metric m = intersect(Metric::from_length_form(t_[n]), ms);
    if (m.length_form() != t_[n]) {
      t_[n] = m.length_form();
      changed.push_back(n);
    }
  }
}

std::size_t UniformGridControlSpace::gradation(const std::vector<std::size_t>& seeds) {
  // The same rule as the octree (edge_log_ratio_from on every grid edge), written
  // independently with the reference bound_by_gradation so that the two check each other.
  const double beta = edge_gradation_ratio(params_);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  auto smallest = [&](std::size_t n) { return Metric::from_length_form(t_[n]).sizes()(0); };
  for (std::size_t s : seeds) heap.emplace(smallest(s), s);
  std::vector<char> seen(t_.size(), 0);
  std::size_t touched = 0;
  while (!heap.empty()) {
    const auto [key, a] = heap.top();
    heap.pop();
    if (key != smallest(a)) continue;
    if (!seen[a]) {
      seen[a] = 1;
      ++touched;
    }
    const int i = static_cast<int>(a % n_), j = static_cast<int>((a / n_) % n_),
              k = static_cast<int>(a / (std::size_t(n_) * n_));
    const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                          {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
    const Metric ma = Metric::from_length_form(t_[a]);
    const double ratio =
        std::exp(edge_log_ratio_from(params_, beta, t_[a], ma.inverse_length_form()));
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n_ || q[1] >= n_ || q[2] >= n_) continue;
      const std::size_t b = id(q[0], q[1], q[2]);
      const Metric mb = bound_by_gradation(node_position(a), ma, node_position(b),
                                           Metric::from_length_form(t_[b]), ratio);
      if ((mb.length_form() - t_[b]).norm() > 1e-9 * t_[b].norm()) {
        t_[b] = mb.length_form();
        heap.emplace(smallest(b), b);
      }
    }
  }
  return touched;
}

ControlSpaceUpdateReport UniformGridControlSpace::build(std::span<const MetricSource> sources,
                                                        BuildMethod method) {
  validate_sources(sources, box_);
  reset();
  ControlSpaceUpdateReport r;
  r.sources = sources.size();
  if (method == BuildMethod::kIntersection) {
    std::vector<std::size_t> changed;
    for (const MetricSource& s : sources) intersect_source(s, changed);
  } else {
    std::vector<Eigen::Matrix3d> sum(t_.size(), Eigen::Matrix3d::Zero());
    std::vector<double> wsum(t_.size(), 0.0);
    const double floor2 = std::pow(1e-9 * box_.diagonal().norm(), 2);
    for (const MetricSource& s : sources) {
      const Metric ms = clamp_sizes(s.metric, params_.h_min, params_.h_max);
      const Eigen::Vector3d p = s.position.cwiseMax(box_.min()).cwiseMin(box_.max());
      int c[3];
      double u[3];
      cell_of(p, c, u);
      for (int i = 0; i < 8; ++i) {
        const std::size_t n = id(c[0] + (i & 1), c[1] + ((i >> 1) & 1), c[2] + ((i >> 2) & 1));
        const double w = 1.0 / std::max((node_position(n) - p).squaredNorm(), floor2);
        sum[n] += w * ms.length_form();
        wsum[n] += w;
      }
    }
    // Extrapolate breadth first: each new ring takes the mean of its valued grid neighbours.
    std::vector<char> valued(t_.size(), 0);
    std::vector<std::size_t> ring;
    for (std::size_t n = 0; n < t_.size(); ++n) {
      if (wsum[n] > 0) {
        t_[n] = sum[n] / wsum[n];
        valued[n] = 1;
        ring.push_back(n);
      }
    }
    while (!ring.empty()) {
      std::vector<std::size_t> next;
      std::vector<char> queued(t_.size(), 0);
      for (std::size_t a : ring) {
        const int i = static_cast<int>(a % n_), j = static_cast<int>((a / n_) % n_),
                  k = static_cast<int>(a / (std::size_t(n_) * n_));
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                              {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n_ || q[1] >= n_ || q[2] >= n_) {
            continue;
          }
          const std::size_t b = id(q[0], q[1], q[2]);
          if (valued[b]) continue;
          sum[b] += t_[a];
          wsum[b] += 1.0;
          if (!queued[b]) {
            queued[b] = 1;
            next.push_back(b);
          }
        }
      }
      for (std::size_t b : next) {
        t_[b] = sum[b] / wsum[b];
        valued[b] = 1;
      }
      ring = std::move(next);
    }
    for (auto& t : t_) {
      t = clamp_sizes(Metric::from_length_form(t), params_.h_min, params_.h_max).length_form();
    }
  }
  std::vector<std::size_t> all(t_.size());
  for (std::size_t n = 0; n < all.size(); ++n) all[n] = n;
  r.nodes_touched = gradation(all);
  return r;
}

ControlSpaceUpdateReport UniformGridControlSpace::update(std::span<const MetricSource> sources,
                                                         bool smooth) {
  validate_sources(sources, box_);
  ControlSpaceUpdateReport r;
  r.sources = sources.size();
  std::vector<std::size_t> changed;
  for (const MetricSource& s : sources) intersect_source(s, changed);
  r.nodes_changed = changed.size();
  if (smooth) r.nodes_touched = gradation(changed);
  return r;
}

ControlSpaceUpdateReport UniformGridControlSpace::smooth() {
  std::vector<std::size_t> all(t_.size());
  for (std::size_t n = 0; n < all.size(); ++n) all[n] = n;
  ControlSpaceUpdateReport r;
  r.nodes_touched = gradation(all);
  return r;
}

ControlSpaceStats UniformGridControlSpace::stats() const {
  ControlSpaceStats s;
  s.leaves = s.cells = std::size_t(n_ - 1) * (n_ - 1) * (n_ - 1);
  s.nodes = t_.size();
  s.bytes = sizeof(*this) + t_.capacity() * sizeof(Eigen::Matrix3d);
  return s;
}

void UniformGridControlSpace::for_each_leaf(
    const std::function<void(const ControlSpaceLeaf&)>& f) const {
  for (int k = 0; k + 1 < n_; ++k) {
    for (int j = 0; j + 1 < n_; ++j) {
      for (int i = 0; i + 1 < n_; ++i) {
        ControlSpaceLeaf leaf;
        leaf.id = static_cast<std::int64_t>(id(i, j, k));
        leaf.box = Eigen::AlignedBox3d(node_position(id(i, j, k)),
                                       node_position(id(i + 1, j + 1, k + 1)));
        for (int c = 0; c < 8; ++c) {
          leaf.corners[c] = static_cast<std::int64_t>(
              id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)));
        }
        f(leaf);
      }
    }
  }
}

void UniformGridControlSpace::for_each_node(
    const std::function<void(std::int64_t, const Eigen::Vector3d&, const Metric&)>& f) const {
  for (std::size_t n = 0; n < t_.size(); ++n) {
    f(static_cast<std::int64_t>(n), node_position(n), Metric::from_length_form(t_[n]));
  }
}

}  // namespace acsmesh
