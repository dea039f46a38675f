#include "dem_reference/liggghts_deck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "dem_reference/liggghts_cycle.h"
#include "dem_reference/stl.h"

namespace burrow::dem {
namespace {

// after every thermo_style (which resets it): a grain leaving the box is a warning, not the end of
// the run (burrow import liggghts compares the final count with the deck's and reports the loss)
constexpr const char* kThermoModify = "thermo_modify lost warn norm no\n";

// numbers in the deck: shortest text that reads back to the same double
std::string N(double v) { return FormatValue(v); }

// LIGGGHTS wants prime seeds above 10000 (fix particletemplate/sphere, insert/pack)
int PrimeAtLeast(int n) {
  auto prime = [](int p) {
    for (int d = 2; d * d <= p; ++d)
      if (p % d == 0) return false;
    return p > 1;
  };
  while (!prime(n)) ++n;
  return n;
}

// the three materials of the deck's atom types: grains, chamber walls, probe
struct TypeMaterials {
  Material m[3];
};

TypeMaterials Types(const DemModel& model) { return {{model.spec.grain, model.spec.wall, model.spec.probe}}; }

// a per-type-pair matrix command: value(i, j) for i, j in 0..2
template <class F>
std::string PairMatrix(const std::string& id, const std::string& property, F value) {
  std::string s = "fix " + id + " all property/global " + property + " peratomtypepair 3";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += " " + N(value(i, j));
  return s + "\n";
}

// the Young's moduli of the three types (replaced before the IP when dem.probe_stiffness_scale
// changes them)
std::string LiggghtsYoungs(const DemModel& m) {
  return "fix m_youngs all property/global youngsModulus peratomtype " + N(m.spec.grain.youngs_modulus) + " " +
         N(m.spec.wall.youngs_modulus) + " " + N(m.spec.probe.youngs_modulus) + "\n";
}

}  // namespace

std::string LiggghtsDataFile(const DemState& s, double density, const LiggghtsBox& box, const std::string& title) {
  std::ostringstream f;
  f << "LIGGGHTS data file: " << title << "\n\n" << s.size() << " atoms\n3 atom types\n\n";
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) f << N(box.lo[k]) << " " << N(box.hi[k]) << " " << axis[k] << "lo " << axis[k] << "hi\n";
  f << "\nAtoms\n\n";
  for (int i = 0; i < s.size(); ++i)
    f << i + 1 << " 1 " << N(2.0 * s.radius[i]) << " " << N(density) << " " << N(s.x[i]) << " " << N(s.y[i]) << " "
      << N(s.z[i]) << "\n";
  f << "\nVelocities\n\n";
  const bool spin = !s.wx.empty();
  for (int i = 0; i < s.size(); ++i)
    f << i + 1 << " " << N(s.vx[i]) << " " << N(s.vy[i]) << " " << N(s.vz[i]) << " " << (spin ? N(s.wx[i]) : "0") << " "
      << (spin ? N(s.wy[i]) : "0") << " " << (spin ? N(s.wz[i]) : "0") << "\n";
  return f.str();
}

std::string LiggghtsFriction(const DemModel& model, double grain_friction) {
  const TypeMaterials t = Types(model);
  // burrow's pair friction: the smaller of the two materials' (contact.h); grain-grain as given
  return PairMatrix("m_friction", "coefficientFriction", [&](int i, int j) {
    return i == 0 && j == 0 ? grain_friction : std::min(t.m[i].friction, t.m[j].friction);
  });
}

std::string LiggghtsPhysics(const DemModel& model, double grain_friction) {
  const TypeMaterials t = Types(model);
  std::ostringstream d;
  d << "neighbor " << N(model.skin) << " bin\nneigh_modify delay 0\n";
  d << "# materials: type 1 grains, 2 chamber walls, 3 probe (burrow's pair mixing, contact.h)\n";
  d << LiggghtsYoungs(model);
  d << "fix m_poisson all property/global poissonsRatio peratomtype " << N(t.m[0].poisson) << " " << N(t.m[1].poisson)
    << " " << N(t.m[2].poisson) << "\n";
  d << PairMatrix("m_restitution", "coefficientRestitution",
                  [&](int i, int j) { return std::sqrt(t.m[i].restitution * t.m[j].restitution); });
  d << LiggghtsFriction(model, grain_friction);
  d << "# Hertz-Mindlin with tangential history; limitForce on: no tensile normal force, as burrow\n"
       "pair_style gran model hertz tangential history limitForce on\npair_coeff * *\n";
  d << "timestep " << N(model.dt) << "\n";
  int k = 0;
  for (const PlaneWall& p : model.spec.planes) {
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::abs(std::abs(p.normal[a]) - 1.0) < 1e-12) axis = a;
    if (axis < 0)
      throw InputError("LIGGGHTS export: plane wall " + std::to_string(k + 1) +
                       " is not axis-aligned (LIGGGHTS' primitive walls are xplane, yplane, zplane)");
    const char* name[3] = {"xplane", "yplane", "zplane"};
    d << "fix wall_plane" << ++k << " all wall/gran model hertz tangential history primitive type 2 " << name[axis]
      << " " << N(p.point[axis]) << " limitForce on\n";
  }
  k = 0;
  for (const CylinderWall& c : model.spec.cylinders)
    d << "fix wall_cylinder" << ++k << " all wall/gran model hertz tangential history primitive type 2 zcylinder "
      << N(c.radius) << " " << N(c.center_x) << " " << N(c.center_y) << " limitForce on\n";
  const double* g = model.spec.gravity;
  const double gm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (gm > 0.0)
    d << "fix gravity all gravity " << N(gm) << " vector " << N(g[0] / gm) << " " << N(g[1] / gm) << " " << N(g[2] / gm)
      << "\n";
  return d.str();
}

std::string LiggghtsIntegrator(const DemModel& model, double speed_cap) {
  if (model.spec.rotation_free) return "fix integrate all nve/sphere\n";
  if (speed_cap > 0.0) return "fix integrate all nve/limit absolute " + N(speed_cap * model.dt) + "\n";
  return "fix integrate all nve\n";
}

namespace {

// the bed's real-friction model with the probe's material: the chamber wall's, friction probe.friction
DemSpec WithProbe(const Scene& sc, const BedSetup& setup) {
  DemSpec spec = PhaseModel(setup, 2).spec;
  spec.probe = spec.wall;
  spec.probe.friction = sc.probe.friction;
  return spec;
}

}  // namespace

DemModel IpModel(const Scene& sc, const BedSetup& setup) {
  DemSpec spec = WithProbe(sc, setup);
  if (const double Gs = sc.dem.probe_stiffness_scale; Gs > 0.0) {
    // only the shear moduli change: G = dem.*_shear_modulus x dem.probe_stiffness_scale
    const auto stiffer = [Gs](const Material& m, double G) {
      return MaterialFromShearModulus(G * Gs, m.poisson, m.density, m.restitution, m.friction);
    };
    spec.grain = stiffer(spec.grain, sc.dem.grain_shear_modulus);
    spec.wall = stiffer(spec.wall, sc.dem.wall_shear_modulus);
    spec.probe = stiffer(spec.probe, sc.dem.wall_shear_modulus);
  }
  spec.max_overlap_ratio = sc.dem.max_overlap;
  // far-field freezing (burrow's engine only; a LIGGGHTS deck integrates every grain)
  spec.freeze_distance = sc.dem.freeze_distance;
  spec.freeze_velocity = sc.dem.freeze_velocity;
  return BuildDemModel(spec);
}

LiggghtsDeck MakeLiggghtsDeck(const Scene& sc, const BedSetup& setup, const LiggghtsExportOptions& opt) {
  if (opt.stage != "bed" && opt.stage != "ip" && opt.stage != "cycle")
    throw InputError("LIGGGHTS export: stage = " + opt.stage + ": allowed are bed, ip, cycle");
  const bool cycle = opt.stage == "cycle";
  if (cycle) ValidateLiggghtsCycle(sc, opt.staves);
  if (opt.mesh_segments < 8 || opt.mesh_segments > 1024)
    throw InputError("--mesh-segments = " + std::to_string(opt.mesh_segments) + ": must be in [8, 1024]");
  if (opt.output_every < 0)
    throw InputError("--output-every = " + std::to_string(opt.output_every) + " steps: must be >= 0 (0: automatic)");
  const bool ip = opt.stage == "ip" || cycle;  // the cycle starts with the installation
  // the cycle's probe wished in place: no initial penetration (stage ip always pushes the probe in)
  const bool wip = cycle && sc.ip.install == "wished_in_place";
  if (ip && sc.ip.depth > 0.9 * setup.bed_height)
    throw InputError("ip.depth = " + FormatValue(sc.ip.depth) + " m: the DEM bed is " + FormatValue(setup.bed_height) +
                     " m high (dem.chamber_scale x chamber.height); use ip.depth <= 0.9 x the bed height");
  // the IP's model (dem.probe_stiffness_scale: stiffer grains while the probe moves, its own dt);
  // the deck's own settling runs with the bed's
  const DemModel model = IpModel(sc, setup), settle = BuildDemModel(WithProbe(sc, setup));
  const bool restiffen = !opt.bed && ip && (model.dt != settle.dt || model.spec.grain.youngs_modulus !=
                                                                         settle.spec.grain.youngs_modulus);
  const ProbeDimensions dims = DimensionsOf(sc.probe);
  const double h_cone = ConeHeight(dims);
  const double Rc = setup.chamber_radius, r_max = model.spec.r_max;

  LiggghtsDeck deck;
  deck.dt = model.dt;
  deck.ip_velocity = sc.ip.velocity;
  deck.ip_depth = sc.ip.depth;
  deck.start_above_surface = 1e-3;  // as burrow dem --stage ip
  deck.probe_length = h_cone + dims.tip_length + dims.neck_length + dims.shaft_length;
  const double travel = deck.start_above_surface + sc.ip.depth;
  deck.ip_steps = ip && !wip ? std::int64_t(std::ceil(travel / sc.ip.velocity / model.dt)) : 0;
  deck.wished_in_place = wip;
  if (wip) deck.wip_settle_max_steps = sc.dem.settle_max_steps;
  deck.output_every = opt.output_every > 0 ? opt.output_every : int(std::max<std::int64_t>(1, deck.ip_steps / 400));
  // the cycle deck samples the IP's loads every kIpSample steps: the interval is a multiple of it
  constexpr int kIpSample = 5;
  if (cycle) {
    if (opt.output_every > 0 && opt.output_every % kIpSample != 0)
      throw InputError("--output-every = " + std::to_string(opt.output_every) +
                       " steps: with --stage cycle must be a multiple of " + std::to_string(kIpSample));
    deck.output_every = std::max(kIpSample, (deck.output_every + kIpSample / 2) / kIpSample * kIpSample);
  }
  deck.particles = opt.bed ? opt.bed->size() : setup.total_particles();

  // the box: the chamber (plus a grain), from below the floor to above the insertion cloud and the
  // probe's top at the start
  double solid = 0.0;
  for (const auto& z : setup.zones) solid += z.count * MeanSphereVolume(z.d_min, z.d_max);
  const double cloud = solid / (setup.insertion_fraction * M_PI * Rc * Rc) + 4.0 * r_max;
  double top = 0.0;
  if (opt.bed) {
    for (int i = 0; i < opt.bed->size(); ++i) top = std::max(top, opt.bed->z[i] + opt.bed->radius[i]);
    deck.surface = opt.bed_surface;
  } else {
    top = deck.cloud_height = cloud;
  }
  // the probe starts above the measured surface; a deck stopped before the bed settled measures
  // the cloud, so the box holds the probe above the cloud too
  const double surface_bound = opt.bed ? opt.bed_surface : std::max(cloud, 1.3 * setup.bed_height);
  if (ip) top = std::max(top, surface_bound + deck.start_above_surface + deck.probe_length);
  const double pad = 2.0 * r_max;
  deck.box.lo[0] = deck.box.lo[1] = -Rc - pad;
  deck.box.hi[0] = deck.box.hi[1] = Rc + pad;
  deck.box.lo[2] = -pad;
  deck.box.hi[2] = top + pad;

  std::ostringstream d;
  d << "# LIGGGHTS 3.8 input deck written by burrow export liggghts (docs/liggghts.md)\n"
    << "# scene: " << sc.title << "\n"
    << "# " << deck.particles << " grains, g = " << N(sc.gravity.g) << " m/s2, dt = " << N(model.dt)
    << " s, rotation " << (model.spec.rotation_free ? "free" : "restricted") << ", stage " << opt.stage << "\n"
    << "# run: mpirun -np 2 liggghts -in in.burrow -echo none -screen /dev/null   (README.md)\n"
    << "# every 'index' variable below can be overridden with -var NAME VALUE\n";
  if (!opt.bed) {
    // burrow's own settling interval is limited by its speed cap (bed_prepare.cpp); here the cap
    // acts every step (nve/limit), so the check only serves the stopping test
    deck.settle_max_steps = setup.max_steps;
    deck.settle_check = std::max<std::int64_t>(setup.check_every, 1000);
    d << "variable settle_max_steps index " << deck.settle_max_steps << "   # [steps] per settling phase\n"
      << "variable settle_check index " << deck.settle_check << "   # [steps] between stopping checks\n";
  }
  if (ip && !wip)
    d << "variable ip_steps index " << deck.ip_steps << "   # [steps] initial penetration (cone point "
      << N(deck.start_above_surface) << " m above the surface to " << N(sc.ip.depth) << " m below at "
      << N(sc.ip.velocity) << " m/s)\n"
      << "variable out_every index " << deck.output_every << "   # [steps] force averaging and output interval\n";
  if (cycle)
    d << "variable cycle_probe_chunks index 0   # [chunks] > 0: after the IP, time this many chunks of the peak test, "
         "print the time per step, stop (the cost probe)\n";
  d << "\natom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
       "units si\nhard_particles yes\n"
       "# columns of sub-domains over the full height: the bed sits low in a tall box\nprocessors * * 1\n";
  if (opt.bed) {
    d << "read_data bed.data\n";
    deck.files.push_back({"bed.data", LiggghtsDataFile(*opt.bed, model.spec.grain.density, deck.box,
                                                       "burrow's settled bed for " + sc.title)});
  } else {
    d << "region domain block " << N(deck.box.lo[0]) << " " << N(deck.box.hi[0]) << " " << N(deck.box.lo[1]) << " "
      << N(deck.box.hi[1]) << " " << N(deck.box.lo[2]) << " " << N(deck.box.hi[2]) << " units box\ncreate_box 3 domain\n";
  }
  d << LiggghtsPhysics(opt.bed ? model : settle, opt.bed ? setup.friction : setup.settle_friction);

  if (!opt.bed) {
    // PRM zones: each zone's grains in its annulus, centres one largest grain from its edges and
    // from the floor and the cloud's top, as burrow's InsertZones (which keeps each grain's own radius)
    d << "\n# PRM zones (burrow's InsertZones): diameters uniform in [d_min, d_max] as five equally likely\n"
         "# sizes, centres in the zone's annulus, a dilute cloud of solid fraction dem.insertion_fraction = "
      << N(setup.insertion_fraction) << "\n";
    constexpr int kSizes = 5;
    int seed = 10007 + 7919 * int(setup.seed % 100000);
    for (size_t k = 0; k < setup.zones.size(); ++k) {
      const PrmZone& z = setup.zones[k];
      const std::string zk = "zone" + std::to_string(k + 1);
      std::string dist = "fix " + zk + "_sizes all particledistribution/discrete/numberbased " +
                         std::to_string(seed = PrimeAtLeast(seed + 1)) + " " + std::to_string(kSizes);
      for (int b = 0; b < kSizes; ++b) {
        const double dia = z.d_min + (z.d_max - z.d_min) * (b + 0.5) / kSizes;
        const std::string id = zk + "_size" + std::to_string(b + 1);
        d << "fix " << id << " all particletemplate/sphere " << (seed = PrimeAtLeast(seed + 1))
          << " atom_type 1 volume_limit 1e-30 density constant " << N(model.spec.grain.density) << " radius constant "
          << N(0.5 * dia) << "\n";
        dist += " " + id + " " + N(1.0 / kSizes);
      }
      d << dist << "\n";
      const double r = 0.5 * z.d_max, z_lo = r, z_hi = cloud - r;
      d << "region " << zk << "_outer cylinder z 0 0 " << N(z.r_outer - r) << " " << N(z_lo) << " " << N(z_hi)
        << " units box\n";
      std::string region = zk + "_outer";
      if (z.r_inner > 0.0) {
        d << "region " << zk << "_inner cylinder z 0 0 " << N(z.r_inner + r) << " " << N(z_lo) << " " << N(z_hi)
          << " side out units box\n"
          << "region " << zk << " intersect 2 " << zk << "_outer " << zk << "_inner units box\n";
        region = zk;
      }
      d << "fix " << zk << "_insert all insert/pack seed " << (seed = PrimeAtLeast(seed + 1)) << " distributiontemplate "
        << zk << "_sizes verbose no maxattempt 2000 insert_every once overlapcheck yes all_in no particles_in_region "
        << z.count << " region " << region << "\n";
    }
    d << LiggghtsIntegrator(settle, setup.speed_cap);
    d << "thermo_style custom step atoms\n" << kThermoModify << "run 1\n";
    for (size_t k = 0; k < setup.zones.size(); ++k) d << "unfix zone" << k + 1 << "_insert\n";
    d << "print \"burrow: inserted $(count(all)) of " << setup.total_particles() << " grains\"\n";
    // the stopping test of bed_prepare.cpp; the computes are current because thermo prints them at
    // the last step of every run
    d << "\n# settling: E_kin / (M |g| d_mean) < " << N(setup.ke_ratio_stop)
      << " (dem.settle_ke_ratio), at least " << setup.min_steps << " steps per phase\n"
      << "compute ke_translation all ke\n"
      << (model.spec.rotation_free ? "compute ke_rotation all erotate/sphere\n" : "")
      << "compute radius all property/atom radius\ncompute mean_radius all reduce ave c_radius\n"
      << "variable ke_ratio equal (c_ke_translation" << (model.spec.rotation_free ? "+c_ke_rotation" : "")
      << ")/(mass(all)*" << N(sc.gravity.g) << "*2*c_mean_radius)\n"
      << "thermo_style custom step atoms ke v_ke_ratio\n" << kThermoModify << "thermo ${settle_check}\n";
    const std::int64_t min_checks = (setup.min_steps + deck.settle_check - 1) / deck.settle_check;
    for (int phase = 1; phase <= 2; ++phase) {
      const std::string p = std::to_string(phase);
      if (phase == 2) {
        d << "# phase 2: the real grain friction soil.friction = " << N(setup.friction) << "\nunfix m_friction\n"
          << LiggghtsFriction(model, setup.friction);
      } else {
        d << "# phase 1: the reduced grain friction dem.settle_friction = " << N(setup.settle_friction) << "\n";
      }
      // run 0: a full set-up (init re-reads the materials); the loop's runs skip it (pre no)
      d << "run 0 post no\nvariable settle" << p << "_checks equal ceil(${settle_max_steps}/${settle_check})\n"
        << "label settle" << p << "\nvariable check" << p << " loop ${settle" << p << "_checks}\n"
        << "run ${settle_check} pre no post no\n"
        << "if \"${ke_ratio} < " << N(setup.ke_ratio_stop) << " && ${check" << p << "} >= " << min_checks
        << "\" then \"jump SELF settled" << p << "\"\n"
        << "next check" << p << "\njump SELF settle" << p << "\n"
        << "print \"burrow: phase " << p << " not settled: E_kin ratio ${ke_ratio} after ${settle_max_steps} steps\"\n"
        << "jump SELF phase" << p << "_end\n"
        << "label settled" << p << "\nprint \"burrow: phase " << p << " settled at step $(step): E_kin ratio ${ke_ratio}\"\n"
        << "label phase" << p << "_end\n";
    }
    if (!model.spec.rotation_free) d << "unfix integrate\n" << LiggghtsIntegrator(model, 0.0);
    if (!ip) d << "write_data bed_settled.data\n";
    if (restiffen)
      d << "# the probe's stages: grains and walls with G x dem.probe_stiffness_scale = " << N(sc.dem.probe_stiffness_scale)
        << ", their time step\nunfix m_youngs\n" << LiggghtsYoungs(model) << "timestep " << N(model.dt) << "\n";
  } else {
    d << LiggghtsIntegrator(model, 0.0);
  }

  if (ip) {
    if (wip)
      d << "\n# ---- installation: the closed probe wished in place on the chamber's axis\n";
    else
      d << "\n# ---- initial penetration: the closed probe down the chamber's axis at ip.velocity = " << N(sc.ip.velocity)
        << " m/s\n";
    if (opt.bed) {
      d << "# the bed's mean surface as burrow measured it (MeasureSettledBed)\nvariable surface equal "
        << N(opt.bed_surface) << "\n";
    } else {
      // burrow's definition (MeasureBed): h = solid volume / ((1 - n_section) chamber area), n_section
      // over the whole cross-section between two coarse grains above the floor and below the top
      const double d_out = setup.zones.back().d_max;
      d << "# the bed's mean surface h = V_solid / ((1 - n) A), n over the cross-section between 2 coarse grains\n"
           "# above the floor and below the highest grain centre (grains counted by their centres), so\n"
           "# h = V_solid x slab height / V_solid in the slab\n"
        << "variable volume atom 4.0/3.0*PI*c_radius^3\ncompute solid all reduce sum v_volume\n"
        << "variable z_top equal bound(all,zmax)\nthermo_style custom step atoms c_solid v_z_top\n" << kThermoModify << "run 0\n"
        << "variable slab_lo equal " << N(2.0 * d_out) << "\nvariable slab_hi equal ${z_top}-" << N(2.0 * d_out) << "\n"
        << "variable in_slab atom v_volume*(z>${slab_lo})*(z<${slab_hi})\ncompute slab_solid all reduce sum v_in_slab\n"
        << "variable surface_now equal c_solid*(${slab_hi}-${slab_lo})/c_slab_solid\n"
        << "thermo_style custom step atoms v_surface_now\n" << kThermoModify << "run 0\nvariable surface equal ${surface_now}\n";
    }
    if (wip)
      d << "# the probe wished in place: its cone point ip.depth below the surface\nvariable z_start equal ${surface}-"
        << N(sc.ip.depth) << "\n";
    else
      d << "variable z_start equal ${surface}+" << N(deck.start_above_surface) << "\n";
    if (cycle) {
      LiggghtsCycleInput in;
      in.dt = model.dt;
      in.start_above_surface = deck.start_above_surface;
      in.grain_diameter_max = 2.0 * r_max;
      in.rotation_free = model.spec.rotation_free;
      in.mesh_segments = opt.mesh_segments;
      in.staves = opt.staves;
      in.ip_output_every = deck.output_every;
      in.ip_sample_every = kIpSample;
      LiggghtsCycleDeck c = LiggghtsCycleText(sc, in);
      d << c.text;
      deck.parts = c.parts;
      for (auto& [path, text] : c.files) deck.files.push_back({path, text});
      deck.cycle_chunk = c.chunk;
      deck.staves = c.staves;
      deck.servo_velocity = c.servo_velocity;
      deck.peak_expansion = c.peak_expansion;
      deck.max_stage_chunks = c.max_stage_chunks;
      deck.advance_limit = c.advance_limit;
      deck.peak_test_chunks = c.peak_test_chunks;
      deck.stage_max_chunks = c.stage_max_chunks;
      deck.meshes = c.meshes;
    }
  }
  if (ip && !cycle) {
    d << "# the parts' meshes (burrow's stl.h, cone point at z = 0) moved to the start; type 3 = probe material\n";
    ProbePose pose;
    pose.z_cone_point = 0.0;
    pose.z_shaft_bottom = h_cone + dims.tip_length + dims.neck_length;
    for (const ProbePart& part : MakeProbeParts(dims, pose, ProbeRates{})) {
      const std::string name = ProbePartName(part.kind);
      deck.parts.push_back(name);
      deck.files.push_back({"meshes/" + name + ".stl", StlText(MeshPart(part, opt.mesh_segments), name)});
      d << "fix " << name << " all mesh/surface/stress file meshes/" << name << ".stl type 3 move 0 0 ${z_start}\n";
    }
    d << "fix probe all wall/gran model hertz tangential history mesh n_meshes " << deck.parts.size() << " meshes";
    for (const auto& p : deck.parts) d << " " << p;
    d << " limitForce on\n";
    for (const auto& p : deck.parts)
      d << "fix move_" << p << " all move/mesh mesh " << p << " linear 0 0 " << N(-sc.ip.velocity) << "\n";
    d << "variable ip_step0 equal $(step)\nvariable t equal step*dt\n"
      << "variable z_cone equal ${z_start}-" << N(sc.ip.velocity) << "*(step-${ip_step0})*dt\n"
      << "# forces.txt: step, t [s], z_cone [m], then fx fy fz [N] of every part: the grains' force on it,\n"
         "# each averaged over the out_every steps up to the row's step\n"
      << "fix forces all ave/time 1 ${out_every} ${out_every} v_t v_z_cone";
    for (const auto& p : deck.parts) d << " f_" << p << "[1] f_" << p << "[2] f_" << p << "[3]";
    d << " file forces.txt\n"
      << "thermo_style custom step atoms ke v_z_cone\n" << kThermoModify << "thermo " << std::max<std::int64_t>(1, deck.ip_steps / 20) << "\n"
      << "print \"burrow: ip starts at step ${ip_step0}: surface ${surface} m, cone point ${z_start} m\"\n"
      << "run ${ip_steps}\nprint \"burrow: ip done at step $(step)\"\n";
  }
  deck.files.insert(deck.files.begin(), {"in.burrow", d.str()});
  return deck;
}

}  // namespace burrow::dem
