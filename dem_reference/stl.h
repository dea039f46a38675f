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

/// The closed surface of a part, n_segments >= 3 sectors around the axis (throws InputError).
std::vector<Triangle> MeshPart(const ProbePart& part, int n_segments);

/// [m3] enclosed volume (divergence theorem); positive for an outward-facing closed mesh.
double MeshVolume(const std::vector<Triangle>& mesh);

/// ASCII STL text of a mesh, solid `name`, coordinates scaled by `scale` (e.g. 1 for metres).
std::string StlText(const std::vector<Triangle>& mesh, const std::string& name, double scale = 1.0);

}  // namespace burrow::dem
