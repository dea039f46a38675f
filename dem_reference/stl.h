// Triangle meshes of the probe's parts for engines that take the probe as meshes (LIGGGHTS
// `fix mesh/surface`, ParaView). Each part (dem_reference/probe.h) is a solid of revolution of its
// half-profile; the mesh revolves every surface edge of the profile in n_segments sectors, so the
// vertices lie on the exact surface (the mesh is inscribed) and the triangles face outwards.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dem_reference/probe.h"

namespace burrow::dem {

struct Triangle {
  std::array<double, 3> a{}, b{}, c{};  ///< [m] vertices, counter-clockwise seen from outside
  std::array<double, 3> normal{};       ///< [-] outward unit normal
};

/// The closed surface of a part, n_segments >= 3 sectors around the axis (throws InputError). A part
/// with a ball (the tilting cone: ProbePart::ball_radius > 0) is the union of its profile solid and
/// the ball, upright (the engine turns it about the ball's centre).
std::vector<Triangle> MeshPart(const ProbePart& part, int n_segments);

/// A stave of a cylinder split along its axis: the closed wedge of the cylinder of radius R [m] about
/// the vertical axis through (axis_x, axis_y) between heights z_bot < z_top [m] and angles
/// theta0 < theta1 [rad], its outer face in n_arc >= 1 sectors. n staves of 2 pi / n together are the
/// cylinder; moved radially apart they are an anchor that expands (LIGGGHTS cannot deform a mesh).
std::vector<Triangle> MeshStave(double R, double z_bot, double z_top, double theta0, double theta1, int n_arc,
                                double axis_x = 0.0, double axis_y = 0.0);

/// [m3] enclosed volume (divergence theorem); positive for an outward-facing closed mesh.
double MeshVolume(const std::vector<Triangle>& mesh);

/// ASCII STL text of a mesh, solid `name`, coordinates scaled by `scale` (e.g. 1 for metres).
std::string StlText(const std::vector<Triangle>& mesh, const std::string& name, double scale = 1.0);

}  // namespace burrow::dem
