#pragma once
// Parametric surfaces with exact differential geometry: the analytic reference ("F") for
// curvature-based metric sources (paper §5) and the shapes of the generated test meshes.
// Principal curvatures come from the first and second fundamental forms at the closest point.

#include <memory>

#include <Eigen/Core>

#include "acsmesh/principal_curvatures.hpp"

namespace acsmesh {

struct SurfaceDerivatives {
  Eigen::Vector3d s, su, sv, suu, suv, svv;
};

struct SurfaceParameter {
  double u = 0.0, v = 0.0;
};

class ParametricSurface {
 public:
  virtual ~ParametricSurface() = default;

  virtual SurfaceDerivatives derivatives(double u, double v) const = 0;
  // Parameter box; periodic directions wrap, the others are clamped.
  virtual double u_min() const = 0;
  virtual double u_max() const = 0;
  virtual double v_min() const = 0;
  virtual double v_max() const = 0;
  virtual bool u_periodic() const = 0;
  virtual bool v_periodic() const = 0;

  Eigen::Vector3d point(double u, double v) const { return derivatives(u, v).s; }
  PrincipalCurvatures curvatures(double u, double v) const;
  // Parameter of the closest surface point: coarse grid search, then Newton on |S(u,v) − p|².
  SurfaceParameter closest_parameter(const Eigen::Vector3d& p) const;
};

// Sphere of radius r centred at the origin; u longitude in [0, 2π), v latitude in [−π/2, π/2].
std::unique_ptr<ParametricSurface> make_sphere(double radius);
// Cylinder of radius r around the z axis; u angle, v height in [z0, z1].
std::unique_ptr<ParametricSurface> make_cylinder(double radius, double z0, double z1);
// Elliptic torus x = (a + b cos v) cos u, y = (c + d cos v) sin u, z = e sin v.
std::unique_ptr<ParametricSurface> make_elliptic_torus(double a, double b, double c, double d,
                                                       double e);
// The paper's T1 surface (DESIGN.md §5): a = 0.05, b = 0.02, c = 0.07, d = 0.01, e = 0.03.
std::unique_ptr<ParametricSurface> make_t1_surface();

}  // namespace acsmesh
