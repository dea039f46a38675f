#include "dem_reference/stl.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"

namespace burrow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Vec = std::array<double, 3>;

Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

void Add(std::vector<Triangle>& mesh, const Vec& a, const Vec& b, const Vec& c) {
  Vec n = Cross(Sub(b, a), Sub(c, a));
  double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0.0)) return;  // degenerate (a vertex on the axis repeated): no area
  mesh.push_back(Triangle{a, b, c, {n[0] / len, n[1] / len, n[2] / len}});
}

// The half-profile of a part in (rho, z), counter-clockwise: its profile's vertices, or for a part
// with a ball (the tilting cone) the outline of the union of its profile solid and the ball, as
// SpherePartContact sees it: from the cone's point up its flank to where the flank enters the ball,
// then the ball's meridian up to its top on the axis. Arc vertices lie on the sphere, at about the
// angular spacing of the n_segments sectors. The part's tilt is not applied (the engine turns it).
std::vector<std::array<double, 2>> HalfProfile(const ProbePart& part, int n_segments) {
  std::vector<std::array<double, 2>> pr;
  if (part.ball_radius <= 0.0) {
    for (int k = 0; k < part.n_vertices; ++k) pr.push_back({part.rho[k], part.z[k]});
    return pr;
  }
  if (part.kind != ProbePartKind::Cone || part.n_vertices != 3)
    throw InputError("mesh: only the cone can carry a ball (the tilting cone's joint)");
  const double R = part.ball_radius, Rc = part.rho[1], zc = part.pivot_z;
  const double h = zc - part.z[0];  // the point lies h below the ball's centre, the rim Rc off the axis at its height
  // the flank from the rim (Rc, 0) to the point (0, -h), relative to the centre: (Rc (1 - s), -h s);
  // it meets the sphere |.| = R where (Rc^2 + h^2) s^2 - 2 Rc^2 s + Rc^2 - R^2 = 0, the larger root
  const double a = Rc * Rc + h * h, b = -2.0 * Rc * Rc, c = Rc * Rc - R * R;
  const double disc = b * b - 4.0 * a * c;
  double phi0 = -0.5 * kPi;  // the arc starts at the ball's bottom when the point is inside the ball
  if (disc >= 0.0) {
    const double s = (-b + std::sqrt(disc)) / (2.0 * a);
    if (s < 1.0) {
      const double rho_i = Rc * (1.0 - s), z_i = -h * s;
      pr.push_back({0.0, zc - h});
      phi0 = std::atan2(z_i, rho_i);
    }
  }
  const int n_arc = std::max(2, int(std::ceil((0.5 * kPi - phi0) / (2.0 * kPi / n_segments))));
  for (int k = 0; k <= n_arc; ++k) {
    const double phi = phi0 + (0.5 * kPi - phi0) * k / n_arc;
    const bool pole = k == n_arc || (k == 0 && phi0 == -0.5 * kPi);  // on the axis exactly
    pr.push_back({pole ? 0.0 : R * std::cos(phi), zc + R * std::sin(phi)});
  }
  return pr;
}

}  // namespace

std::vector<Triangle> MeshPart(const ProbePart& part, int n_segments) {
  if (n_segments < 3)
    throw InputError("mesh segments = " + std::to_string(n_segments) + ": at least 3 sectors around the axis");
  std::vector<Triangle> mesh;
  auto at = [&](double rho, double z, int s) {
    double a = 2.0 * kPi * s / n_segments;
    return Vec{part.axis_x + rho * std::cos(a), part.axis_y + rho * std::sin(a), z};
  };
  const std::vector<std::array<double, 2>> pr = HalfProfile(part, n_segments);
  const int n = int(pr.size());
  for (int k = 0; k < n; ++k) {
    double r0 = pr[k][0], z0 = pr[k][1], r1 = pr[(k + 1) % n][0], z1 = pr[(k + 1) % n][1];
    if (r0 == 0.0 && r1 == 0.0) continue;  // the axis
    // the profile is counter-clockwise in (rho, z): revolving edge (0 -> 1) with increasing angle
    // gives outward faces for the order (p0(s), p1(s), p1(s+1)), (p0(s), p1(s+1), p0(s+1))
    for (int s = 0; s < n_segments; ++s) {
      Vec a = at(r0, z0, s), b = at(r1, z1, s), c = at(r1, z1, s + 1), d = at(r0, z0, s + 1);
      if (r1 > 0.0) Add(mesh, a, c, b);
      if (r0 > 0.0) Add(mesh, a, d, c);
    }
  }
  return mesh;
}

std::vector<Triangle> MeshStave(double R, double z_bot, double z_top, double theta0, double theta1, int n_arc,
                                double axis_x, double axis_y) {
  if (n_arc < 1) throw InputError("stave sectors = " + std::to_string(n_arc) + ": at least 1");
  if (!(R > 0.0) || !(z_top > z_bot) || !(theta1 > theta0) || theta1 - theta0 > 2.0 * kPi)
    throw InputError("stave: needs R > 0, z_bot < z_top and 0 < theta1 - theta0 <= 2 pi");
  std::vector<Triangle> mesh;
  auto at = [&](double rho, double z, int s) {
    double a = theta0 + (theta1 - theta0) * s / n_arc;
    return Vec{axis_x + rho * std::cos(a), axis_y + rho * std::sin(a), z};
  };
  const Vec c0{axis_x, axis_y, z_bot}, c1{axis_x, axis_y, z_top};
  for (int s = 0; s < n_arc; ++s) {
    const Vec a = at(R, z_bot, s), b = at(R, z_bot, s + 1), c = at(R, z_top, s + 1), d = at(R, z_top, s);
    Add(mesh, a, b, c);  // outer face (angle increasing counter-clockwise seen from above)
    Add(mesh, a, c, d);
    Add(mesh, c1, d, c);  // top
    Add(mesh, c0, b, a);  // bottom
  }
  // the two radial faces: at theta0 facing -e_theta, at theta1 facing +e_theta
  const Vec a0 = at(R, z_bot, 0), d0 = at(R, z_top, 0), b1 = at(R, z_bot, n_arc), c1r = at(R, z_top, n_arc);
  Add(mesh, c0, a0, d0);
  Add(mesh, c0, d0, c1);
  Add(mesh, c0, c1r, b1);
  Add(mesh, c0, c1, c1r);
  return mesh;
}

double MeshVolume(const std::vector<Triangle>& mesh) {
  double v = 0.0;
  for (const auto& t : mesh) {
    Vec c = Cross(t.b, t.c);
    v += t.a[0] * c[0] + t.a[1] * c[1] + t.a[2] * c[2];
  }
  return v / 6.0;
}

std::string StlText(const std::vector<Triangle>& mesh, const std::string& name, double scale) {
  std::string out = "solid " + name + "\n";
  char buf[256];
  auto vertex = [&](const Vec& p) {
    std::snprintf(buf, sizeof buf, "      vertex %.9e %.9e %.9e\n", p[0] * scale, p[1] * scale, p[2] * scale);
    out += buf;
  };
  for (const auto& t : mesh) {
    std::snprintf(buf, sizeof buf, "  facet normal %.9e %.9e %.9e\n    outer loop\n", t.normal[0], t.normal[1],
                  t.normal[2]);
    out += buf;
    vertex(t.a), vertex(t.b), vertex(t.c);
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid " + name + "\n";
  return out;
}

}  // namespace burrow::dem
