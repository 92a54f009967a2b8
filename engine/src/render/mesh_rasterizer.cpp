#include "acsmesh/mesh_rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "acsmesh/input_error.hpp"

namespace acsmesh {

namespace {

struct Camera {
  Eigen::Matrix3d rotation;  // world -> view (x right, y up, z towards the viewer)
  Eigen::Vector3d centre;
  double scale = 1.0;  // world units -> pixels
  int width = 0, height = 0;

  Eigen::Vector3d to_screen(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = rotation * (p - centre);
    return {0.5 * width + scale * v.x(), 0.5 * height - scale * v.y(), v.z()};
  }
};

Camera make_camera(const PolyMesh& mesh, const RasterView& view) {
  const double az = view.azimuth_degrees * M_PI / 180.0;
  const double el = view.elevation_degrees * M_PI / 180.0;
  // Viewer direction (from the model towards the eye) and an orthonormal screen frame.
  const Eigen::Vector3d eye(-std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el),
                            std::sin(el));
  Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(eye);
  if (right.norm() < 1e-9) right = Eigen::Vector3d::UnitX();
  right.normalize();
  const Eigen::Vector3d up = eye.cross(right);
  Camera c;
  c.rotation.row(0) = right;
  c.rotation.row(1) = up;
  c.rotation.row(2) = eye;
  c.width = view.width;
  c.height = view.height;
  Eigen::AlignedBox2d extent;
  Eigen::AlignedBox3d box = bounding_box(mesh);
  c.centre = box.center();
  for (auto v : mesh.vertices()) {
    const Eigen::Vector3d q = c.rotation * (to_eigen(mesh.point(v)) - c.centre);
    extent.extend(Eigen::Vector2d(q.x(), q.y()));
  }
  const Eigen::Vector2d size = extent.sizes().cwiseMax(1e-300);
  const double usable = 1.0 - 2.0 * view.margin;
  c.scale = usable * std::min(view.width / size.x(), view.height / size.y());
  c.centre = c.centre + c.rotation.transpose() *
                            Eigen::Vector3d(extent.center().x(), extent.center().y(), 0.0);
  return c;
}

class Canvas {
 public:
  Canvas(int w, int h)
      : image_{w, h, std::vector<std::uint8_t>(3u * w * h, 255)},
        depth_(static_cast<std::size_t>(w) * h, -std::numeric_limits<double>::infinity()) {}

  // Writes the pixel when it is nearer than what is there (bias lets edges win over faces).
  void plot(int x, int y, double z, const std::array<std::uint8_t, 3>& colour, double bias = 0) {
    if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
    const std::size_t i = static_cast<std::size_t>(y) * image_.width + x;
    if (z + bias < depth_[i]) return;
    depth_[i] = std::max(depth_[i], z);
    std::copy(colour.begin(), colour.end(), image_.rgb.begin() + 3 * i);
  }

  void fill_triangle(const std::array<Eigen::Vector3d, 3>& s,
                     const std::array<std::uint8_t, 3>& colour) {
    const double x0 = std::floor(std::min({s[0].x(), s[1].x(), s[2].x()}));
    const double x1 = std::ceil(std::max({s[0].x(), s[1].x(), s[2].x()}));
    const double y0 = std::floor(std::min({s[0].y(), s[1].y(), s[2].y()}));
    const double y1 = std::ceil(std::max({s[0].y(), s[1].y(), s[2].y()}));
    const double area = edge(s[0], s[1], s[2].x(), s[2].y());
    if (std::abs(area) < 1e-12) return;
    for (int y = std::max(0, int(y0)); y <= std::min(image_.height - 1, int(y1)); ++y) {
      for (int x = std::max(0, int(x0)); x <= std::min(image_.width - 1, int(x1)); ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = edge(s[1], s[2], px, py) / area;
        const double w1 = edge(s[2], s[0], px, py) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        plot(x, y, w0 * s[0].z() + w1 * s[1].z() + w2 * s[2].z(), colour);
      }
    }
  }

  void draw_line(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const std::array<std::uint8_t, 3>& colour, double bias) {
    const double len = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
    const int steps = std::max(1, static_cast<int>(std::ceil(len)));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / steps);
      plot(static_cast<int>(p.x()), static_cast<int>(p.y()), p.z(), colour, bias);
    }
  }

  RasterImage take() { return std::move(image_); }

 private:
  static double edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double x, double y) {
    return (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
  }
  RasterImage image_;
  std::vector<double> depth_;
};

}  // namespace

RasterImage rasterize_mesh(const PolyMesh& mesh, std::span<const std::uint8_t> highlighted_edges,
                           const RasterView& view) {
  if (view.width < 16 || view.height < 16 || view.width > 8192 || view.height > 8192) {
    throw InputError(InputError::Kind::kInvalidParameter, "rasterizer", "size",
                     "width and height must be in [16, 8192]");
  }
  Canvas canvas(view.width, view.height);
  if (mesh.n_faces() == 0) return canvas.take();
  const Camera cam = make_camera(mesh, view);
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.5, 1.0).normalized();  // view space
  std::vector<Eigen::Vector3d> w;
  for (auto f : mesh.faces()) {
    w.clear();
    for (auto v : mesh.fv_range(f)) w.push_back(to_eigen(mesh.point(v)));
    if (w.size() < 3) continue;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (std::size_t i = 1; i + 1 < w.size(); ++i) n += (w[i] - w[0]).cross(w[i + 1] - w[0]);
    n = cam.rotation * n;
    if (n.norm() == 0.0) continue;
    n.normalize();
    // Two-sided lighting; back faces tinted so that open meshes read clearly.
    const double shade = 0.25 + 0.75 * std::abs(n.dot(light));
    const bool front = n.z() >= 0;
    const std::array<std::uint8_t, 3> colour{
        static_cast<std::uint8_t>((front ? 150 : 200) * shade),
        static_cast<std::uint8_t>((front ? 185 : 160) * shade),
        static_cast<std::uint8_t>((front ? 225 : 140) * shade)};
    const Eigen::Vector3d s0 = cam.to_screen(w[0]);
    for (std::size_t i = 1; i + 1 < w.size(); ++i) {
      canvas.fill_triangle({s0, cam.to_screen(w[i]), cam.to_screen(w[i + 1])}, colour);
    }
  }
  // Edges are drawn after all faces with a small depth bias so that hidden edges stay hidden.
  const Eigen::AlignedBox3d box = bounding_box(mesh);
  const double bias = 2e-3 * box.diagonal().norm();
  for (auto e : mesh.edges()) {
    const bool feature = static_cast<std::size_t>(e.idx()) < highlighted_edges.size() &&
                         highlighted_edges[e.idx()] != 0;
    if (!view.draw_edges && !feature) continue;
    auto h = mesh.halfedge_handle(e, 0);
    const Eigen::Vector3d a = cam.to_screen(to_eigen(mesh.point(mesh.from_vertex_handle(h))));
    const Eigen::Vector3d b = cam.to_screen(to_eigen(mesh.point(mesh.to_vertex_handle(h))));
    canvas.draw_line(a, b,
                     feature ? std::array<std::uint8_t, 3>{200, 20, 20}
                             : std::array<std::uint8_t, 3>{40, 45, 60},
                     bias);
  }
  return canvas.take();
}

}  // namespace acsmesh
