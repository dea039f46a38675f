// Part meshes: closed, outward, and enclosing the inscribed polygonal solid's exact volume.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <string>
#include <tuple>

#include "common/error.h"
#include "dem_reference/stl.h"

namespace burrow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<ProbePart> StudyParts() {
  ProbeDimensions d;
  ProbePose p;
  double h_cone = d.cone_radius / std::tan(0.5 * d.cone_angle * kPi / 180.0);
  p.z_cone_point = 0.2;
  p.z_shaft_bottom = 0.2 + h_cone + d.tip_length + d.neck_length;
  p.u_S = 0.003;
  p.u_T = 0.005;
  p.x_cone = 0.001;
  return MakeProbeParts(d, p, {});
}

// the exact volume of the solid whose cross-sections are inscribed regular n-gons
double InscribedVolume(const ProbePart& part, int n) {
  double k = 0.5 * n * std::sin(2 * kPi / n);  // polygon area / R^2
  if (part.kind == ProbePartKind::Cone) return k * part.rho_max * part.rho_max * (part.z_max - part.z_min) / 3.0;
  return k * part.rho_max * part.rho_max * (part.z_max - part.z_min);
}

// closed and consistently oriented: every directed edge is matched by its reverse once
void ExpectClosedAndOriented(const std::vector<Triangle>& mesh, const std::string& what) {
  std::map<std::tuple<long, long, long, long, long, long>, int> edges;
  auto key = [](const std::array<double, 3>& p, const std::array<double, 3>& q) {
    auto r = [](double v) { return std::lround(v * 1e9); };
    return std::make_tuple(r(p[0]), r(p[1]), r(p[2]), r(q[0]), r(q[1]), r(q[2]));
  };
  for (const auto& t : mesh) {
    ++edges[key(t.a, t.b)], ++edges[key(t.b, t.c)], ++edges[key(t.c, t.a)];
    EXPECT_NEAR(std::hypot(t.normal[0], t.normal[1], t.normal[2]), 1.0, 1e-12);
  }
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1) << what;
    auto rev = std::make_tuple(std::get<3>(e), std::get<4>(e), std::get<5>(e), std::get<0>(e), std::get<1>(e),
                               std::get<2>(e));
    EXPECT_EQ(edges.count(rev), 1u) << what << ": open edge";
  }
}

TEST(PartMesh, ClosedOutwardAndExactVolume) {
  for (const auto& part : StudyParts()) {
    for (int n : {3, 16, 96}) {
      auto mesh = MeshPart(part, n);
      EXPECT_NEAR(MeshVolume(mesh), InscribedVolume(part, n), 1e-12 * InscribedVolume(part, 3))
          << ProbePartName(part.kind) << " n " << n;
      ExpectClosedAndOriented(mesh, std::string(ProbePartName(part.kind)) + " n " + std::to_string(n));
    }
  }
}

// The tilting cone's mesh is the union of the cone and its ball (the joint of the cone's radius about
// the centre of its base), as the contact sees it: closed, outward, its vertices on the surface the
// contact finds, and its volume that of the union, integrated here over the height from the two
// radii, max(cone, ball) (the inscribed mesh a little below it).
TEST(PartMesh, TiltingConeIsTheUnionOfItsConeAndItsBall) {
  for (double angle : {60.0, 100.0}) {  // the flank leaves the ball; a blunt cone inside its ball
    ProbeDimensions d;
    d.cone_tilts = true;
    d.cone_angle = angle;
    const double h = ConeHeight(d), Rc = d.cone_radius;
    ProbePose p;
    p.z_cone_point = 0.2;
    p.z_shaft_bottom = 0.2 + h + d.tip_length + d.neck_length;
    const ProbePart cone = MakeProbeParts(d, p, {}).back();
    ASSERT_TRUE(cone.tilted && cone.ball_radius == Rc);
    const auto mesh = MeshPart(cone, 96);
    ExpectClosedAndOriented(mesh, "tilting cone " + std::to_string(angle));
    for (const auto& t : mesh)
      for (const auto& v : {t.a, t.b, t.c}) {
        PartContact c;
        ASSERT_TRUE(SpherePartContact(cone, v[0], v[1], v[2], 1e-6, c));
        EXPECT_NEAR(c.delta, 1e-6, 1e-10) << "cone angle " << angle;
      }
    const double zb = p.z_cone_point + h;
    double V = 0.0;
    const int steps = 200000;
    for (int k = 0; k < steps; ++k) {
      const double z = p.z_cone_point - Rc + (2.0 * Rc + h) * (k + 0.5) / steps;
      const double cone_r = z >= p.z_cone_point && z <= zb ? Rc * (z - p.z_cone_point) / h : 0.0;
      const double ball_r = std::sqrt(std::max(0.0, Rc * Rc - (z - zb) * (z - zb)));
      const double r = std::max(cone_r, ball_r);
      V += kPi * r * r * (2.0 * Rc + h) / steps;
    }
    EXPECT_LT(MeshVolume(mesh), V);
    EXPECT_GT(MeshVolume(mesh), 0.997 * V) << "cone angle " << angle;
  }
}

TEST(PartMesh, VerticesLieOnTheExactSurface) {
  for (const auto& part : StudyParts())
    for (const auto& t : MeshPart(part, 24))
      for (const auto& v : {t.a, t.b, t.c}) {
        PartContact c;
        // a tiny sphere at a vertex touches the part with overlap = its radius (distance 0)
        ASSERT_TRUE(SpherePartContact(part, v[0], v[1], v[2], 1e-6, c));
        EXPECT_NEAR(c.delta, 1e-6, 1e-12) << ProbePartName(part.kind);
      }
}

TEST(PartMesh, StlTextAndBadInput) {
  auto parts = StudyParts();
  auto mesh = MeshPart(parts[0], 8);
  std::string stl = StlText(mesh, "shaft", 1000.0);
  EXPECT_EQ(stl.rfind("solid shaft\n", 0), 0u);
  size_t facets = 0;
  for (size_t p = stl.find("facet normal"); p != std::string::npos; p = stl.find("facet normal", p + 1)) ++facets;
  EXPECT_EQ(facets, mesh.size());
  EXPECT_NE(stl.find("endsolid shaft"), std::string::npos);
  EXPECT_THROW(MeshPart(parts[0], 2), InputError);
}

// A stave is a closed outward wedge whose volume is its share of the inscribed polygonal cylinder,
// and n staves of 2 pi / n enclose the cylinder's mesh volume.
TEST(StaveMesh, ClosedOutwardWedgesMakeTheCylinder) {
  const double R = 0.006, h = 0.004;
  const int staves = 8, n_arc = 6;
  double total = 0.0;
  for (int k = 0; k < staves; ++k) {
    auto mesh = MeshStave(R, 0.01, 0.01 + h, 2 * kPi * k / staves, 2 * kPi * (k + 1) / staves, n_arc, 0.001, -0.002);
    ASSERT_EQ(mesh.size(), size_t(4 * n_arc + 4));
    const double v = MeshVolume(mesh);
    EXPECT_NEAR(v, 0.5 * n_arc * std::sin(2 * kPi / (staves * n_arc)) * R * R * h, 1e-15);
    // outward: every face's normal points away from the wedge's centroid
    const double a = 2 * kPi * (k + 0.5) / staves;
    const double cx = 0.001 + 0.5 * R * std::cos(a), cy = -0.002 + 0.5 * R * std::sin(a), cz = 0.01 + 0.5 * h;
    for (const auto& t : mesh) {
      const double mx = (t.a[0] + t.b[0] + t.c[0]) / 3 - cx, my = (t.a[1] + t.b[1] + t.c[1]) / 3 - cy,
                   mz = (t.a[2] + t.b[2] + t.c[2]) / 3 - cz;
      EXPECT_GT(mx * t.normal[0] + my * t.normal[1] + mz * t.normal[2], 0.0);
    }
    total += v;
  }
  EXPECT_NEAR(total, 0.5 * staves * n_arc * std::sin(2 * kPi / (staves * n_arc)) * R * R * h, 1e-14);
  EXPECT_THROW(MeshStave(R, 0.0, h, 0.0, 1.0, 0), InputError);
  EXPECT_THROW(MeshStave(R, h, 0.0, 0.0, 1.0, 2), InputError);
}

}  // namespace
}  // namespace burrow::dem
