// The probe's rigid parts: exact sphere contacts against analytic geometry and against a
// brute-force surface sampling; surface velocities; impossible poses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "dem_reference/probe.h"

namespace burrow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

ProbeDimensions Study() { return ProbeDimensions{}; }  // the study's probe (D_S 37.4 mm, d_c 35.6 mm)

// a closed probe with its cone point at z = 0.1 m
ProbePose Closed(const ProbeDimensions& d, double u_S = 0.0, double u_T = 0.0) {
  double h_cone = d.cone_radius / std::tan(0.5 * d.cone_angle * kPi / 180.0);
  ProbePose p;
  p.z_cone_point = 0.1;
  p.z_shaft_bottom = 0.1 + h_cone + d.tip_length + d.neck_length;
  p.u_S = u_S;
  p.u_T = u_T;
  return p;
}

const ProbePart& Find(const std::vector<ProbePart>& parts, ProbePartKind k) {
  for (const auto& p : parts)
    if (p.kind == k) return p;
  throw std::runtime_error("part missing");
}

TEST(ProbeParts, ShaftSideContactIsRadial) {
  auto d = Study();
  auto pose = Closed(d, 0.002);
  auto parts = MakeProbeParts(d, pose, {});
  const auto& shaft = Find(parts, ProbePartKind::Shaft);
  double R = d.shaft_radius + 0.002, r = 1e-3, delta = 1e-5;
  double zc = pose.z_shaft_bottom + 0.5 * d.shaft_length;
  // a grain at 30 degrees around the axis, touching the side
  double a = kPi / 6, rho = R + r - delta;
  PartContact c;
  ASSERT_TRUE(SpherePartContact(shaft, rho * std::cos(a), rho * std::sin(a), zc, r, c));
  EXPECT_NEAR(c.delta, delta, 1e-15);
  EXPECT_NEAR(c.nx, -std::cos(a), 1e-12);  // from the centre towards the axis
  EXPECT_NEAR(c.ny, -std::sin(a), 1e-12);
  EXPECT_NEAR(c.nz, 0.0, 1e-12);
  EXPECT_NEAR(std::hypot(c.cx, c.cy), R, 1e-15);
  // just apart
  EXPECT_FALSE(SpherePartContact(shaft, R + r + 1e-9, 0.0, zc, r, c));
}

TEST(ProbeParts, ConePointAndSlant) {
  auto d = Study();
  auto pose = Closed(d);
  auto parts = MakeProbeParts(d, pose, {});
  const auto& cone = Find(parts, ProbePartKind::Cone);
  double r = 1e-3, delta = 2e-5;
  PartContact c;
  // below the point on the axis: vertical normal
  ASSERT_TRUE(SpherePartContact(cone, 0.0, 0.0, pose.z_cone_point - r + delta, r, c));
  EXPECT_NEAR(c.delta, delta, 1e-15);
  EXPECT_NEAR(c.nz, 1.0, 1e-12);
  // beside the slant: the normal of a 60 degree cone's surface is 30 degrees below horizontal
  double half = 0.5 * d.cone_angle * kPi / 180.0;
  double h_cone = d.cone_radius / std::tan(half);
  double zs = pose.z_cone_point + 0.5 * h_cone, rs = 0.5 * d.cone_radius;  // mid-slant surface point
  double outward_r = std::cos(half), outward_z = -std::sin(half);          // outward normal in (rho, z)
  double gap = r - delta;
  ASSERT_TRUE(SpherePartContact(cone, rs + gap * outward_r, 0.0, zs + gap * outward_z, r, c));
  EXPECT_NEAR(c.delta, delta, 1e-14);
  EXPECT_NEAR(c.nx, -outward_r, 1e-12);
  EXPECT_NEAR(c.nz, -outward_z, 1e-12);
}

TEST(ProbeParts, CentreInsideIsPushedOutThroughTheNearestFace) {
  auto d = Study();
  auto pose = Closed(d);
  auto parts = MakeProbeParts(d, pose, {});
  const auto& shaft = Find(parts, ProbePartKind::Shaft);
  double r = 1e-3, depth = 2e-4;
  double zc = pose.z_shaft_bottom + 0.5 * d.shaft_length;
  PartContact c;
  ASSERT_TRUE(SpherePartContact(shaft, d.shaft_radius - depth, 0.0, zc, r, c));
  EXPECT_NEAR(c.delta, r + depth, 1e-15);
  // n points from the centre into the part: the contact force (along -n) pushes it out (+x)
  EXPECT_NEAR(c.nx, -1.0, 1e-12);
}

TEST(ProbeParts, SurfaceVelocityOfExpandingAndMovingParts) {
  auto d = Study();
  auto pose = Closed(d, 0.001, 0.003);
  ProbeRates v;
  v.v_S = 0.01;
  v.v_shaft = -0.02;
  v.v_T = 0.05;
  v.v_cone = -0.05;
  v.v_x = 0.8;
  auto parts = MakeProbeParts(d, pose, v);
  double r = 1e-3, delta = 1e-6;
  PartContact c;
  const auto& shaft = Find(parts, ProbePartKind::Shaft);
  double R = d.shaft_radius + 0.001;
  ASSERT_TRUE(SpherePartContact(shaft, 0.0, R + r - delta, pose.z_shaft_bottom + 0.05, r, c));
  EXPECT_NEAR(c.vx, 0.0, 1e-15);
  EXPECT_NEAR(c.vy, 0.01, 1e-15);   // the wall moves out at v_S
  EXPECT_NEAR(c.vz, -0.02, 1e-15);  // and down with the shaft
  // on the shaft's bottom face at half the radius: the radial velocity is half of v_S
  ASSERT_TRUE(SpherePartContact(shaft, 0.5 * R, 0.0, pose.z_shaft_bottom - r + delta, r, c));
  EXPECT_NEAR(c.vx, 0.005, 1e-15);
  const auto& tip = Find(parts, ProbePartKind::Tip);
  double RT = d.cone_radius + 0.003;
  ASSERT_TRUE(SpherePartContact(tip, -(RT + r - delta), 0.0, 0.5 * (tip.z_min + tip.z_max), r, c));
  EXPECT_NEAR(c.vx, -0.05, 1e-15);
  EXPECT_NEAR(c.vz, -0.05, 1e-15);
  const auto& cone = Find(parts, ProbePartKind::Cone);
  ASSERT_TRUE(SpherePartContact(cone, 0.0, 0.0, pose.z_cone_point - r + delta, r, c));
  EXPECT_NEAR(c.vx, 0.8, 1e-15);
}

TEST(ProbeParts, LateralOffsetMovesOnlyTheCone) {
  auto d = Study();
  auto pose = Closed(d);
  pose.x_cone = 0.004;
  auto parts = MakeProbeParts(d, pose, {});
  EXPECT_DOUBLE_EQ(Find(parts, ProbePartKind::Cone).axis_x, 0.004);
  EXPECT_DOUBLE_EQ(Find(parts, ProbePartKind::Tip).axis_x, 0.0);
  PartContact c;
  double r = 1e-3;
  EXPECT_TRUE(SpherePartContact(Find(parts, ProbePartKind::Cone), 0.004, 0.0, pose.z_cone_point - r + 1e-6, r, c));
  EXPECT_FALSE(SpherePartContact(Find(parts, ProbePartKind::Cone), 0.0, 0.0, pose.z_cone_point - r + 1e-6, r, c));
}

TEST(ProbeParts, NeckAppearsWhenTheProbeOpens) {
  auto d = Study();
  auto pose = Closed(d);
  EXPECT_EQ(MakeProbeParts(d, pose, {}).size(), 4u);
  d.neck_length = 0.0;
  pose = Closed(d);
  EXPECT_EQ(MakeProbeParts(d, pose, {}).size(), 3u);  // closed with no neck: shaft sits on the tip
  pose.z_shaft_bottom += 0.01;                       // the tip pushed 10 mm ahead: a neck of 10 mm
  auto parts = MakeProbeParts(d, pose, {});
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_NEAR(Find(parts, ProbePartKind::Neck).z_max - Find(parts, ProbePartKind::Neck).z_min, 0.01, 1e-15);
}

TEST(ProbeParts, ImpossiblePosesAreNamed) {
  auto d = Study();
  auto pose = Closed(d);
  pose.z_shaft_bottom -= 0.05;  // shaft bottom below the tip anchor's top
  try {
    MakeProbeParts(d, pose, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shaft bottom height"), std::string::npos) << e.what();
  }
  pose = Closed(d);
  pose.u_S = NAN;
  EXPECT_THROW(MakeProbeParts(d, pose, {}), InputError);
  d.cone_radius = 0.02;  // larger than the shaft
  EXPECT_THROW(MakeProbeParts(d, Closed(d), {}), InputError);
}

// Brute force: the distance from random points to a part's surface, sampled on a fine grid of the
// profile's edges and around the axis, agrees with the exact contact to the sampling resolution.
TEST(ProbeParts, AgreesWithSampledSurfaceDistance) {
  auto d = Study();
  auto pose = Closed(d, 0.004, 0.006);
  pose.x_cone = 0.002;
  auto parts = MakeProbeParts(d, pose, {});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int n_edge = 400, n_around = 360;
  for (const auto& part : parts) {
    // surface samples: each surface edge of the profile revolved around the axis
    std::vector<std::array<double, 3>> pts;
    for (int k = 0; k < part.n_vertices; ++k) {
      int k1 = (k + 1) % part.n_vertices;
      if (part.rho[k] == 0.0 && part.rho[k1] == 0.0) continue;
      for (int s = 0; s <= n_edge; ++s) {
        double t = double(s) / n_edge;
        double pr = part.rho[k] + t * (part.rho[k1] - part.rho[k]), pz = part.z[k] + t * (part.z[k1] - part.z[k]);
        for (int a = 0; a < n_around; ++a) {
          double ang = 2 * kPi * a / n_around;
          pts.push_back({part.axis_x + pr * std::cos(ang), part.axis_y + pr * std::sin(ang), pz});
        }
      }
    }
    double r = 2e-3;
    int touching = 0;
    for (int trial = 0; trial < 60; ++trial) {
      double ang = 2 * kPi * U(rng), rr = (part.rho_max + r) * std::sqrt(U(rng)) * 1.05;
      double x = part.axis_x + rr * std::cos(ang), y = part.axis_y + rr * std::sin(ang);
      double z = part.z_min - r + (part.z_max - part.z_min + 2 * r) * U(rng);
      double best = INFINITY;
      for (const auto& q : pts) best = std::min(best, std::hypot(q[0] - x, q[1] - y, q[2] - z));
      PartContact c;
      bool hit = SpherePartContact(part, x, y, z, r, c);
      // sampling step: the larger of the edge spacing and the arc spacing at the largest radius
      double h = std::max(0.2 * part.rho_max / n_edge * 10, part.rho_max * 2 * kPi / n_around);
      if (hit) {
        ++touching;
        // outside: delta = r - distance; inside: r + distance (then the sample distance is to the surface too)
        double dist = std::abs(r - c.delta);
        EXPECT_NEAR(dist, best, h) << ProbePartName(part.kind) << " trial " << trial;
        EXPECT_NEAR(std::hypot(c.nx, c.ny, c.nz), 1.0, 1e-12);
        EXPECT_NEAR(std::hypot(c.cx - x, c.cy - y, c.cz - z), dist, 1e-12);
      } else {
        EXPECT_GT(best, r - h) << ProbePartName(part.kind) << " trial " << trial;
      }
    }
    EXPECT_GT(touching, 10) << ProbePartName(part.kind);
  }
}

}  // namespace
}  // namespace burrow::dem
