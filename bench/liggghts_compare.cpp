// Side-by-side speed comparison of burrow's DEM against LIGGGHTS 3.8 on the same settled bed.
// Three subcommands; bench/liggghts_compare.sh runs them and LIGGGHTS in one go.
//
//   liggghts_compare prepare <dir>            settle a ~40,000-grain bed in the chamber, save <dir>/bed.txt
//   liggghts_compare relax <dir> <q> <f>      q overdamped + f free steps on the saved bed, save it again
//   liggghts_compare export <dir> <steps>     write <dir>/bed.data + <dir>/in.bench for LIGGGHTS
//   liggghts_compare run <dir> <steps> <threads> [repeats]
//                                             load the bed, time <steps> steps, print one JSON line
//                                             per repeat (every repeat starts from the saved bed)
//
// The scene (the same in both engines): quartz-sand grains of the study (G = 32 GPa, nu = 0.19,
// 2650 kg/m3, e = 0.5, mu = 0.275), radii uniform in [0.9, 1.1] mm, in a steel chamber (floor
// z = 0 and cylinder R_c = 45 mm; G = 74 GPa, nu = 0.265, mu_wall = 0.35 -> pair friction 0.275),
// free rotation, g = 9.81 m/s2, dt = 0.2 T_R(r_min), skin 0.3 r_max, Hertz-Mindlin with history.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "dem_reference/bed.h"
#include "dem_reference/contact.h"
#include "dem_reference/engine.h"
#include "dem_reference/liggghts_deck.h"

namespace {

using namespace burrow::dem;

constexpr int kParticles = 40000;
constexpr double kRmin = 0.9e-3, kRmax = 1.1e-3;  // [m]
constexpr double kChamber = 0.045;                  // [m] R_c
constexpr double kGravity = 9.81;                   // [m/s2]

DemSpec SceneSpec(double g) {
  DemSpec s;  // defaults: the study's quartz sand grains and steel walls
  s.r_min = kRmin;
  s.r_max = kRmax;
  s.gravity[2] = -g;
  s.rotation_free = true;
  s.planes.push_back(PlaneWall{{0, 0, 0}, {0, 0, 1}});
  s.cylinders.push_back(CylinderWall{0, 0, kChamber});
  return s;
}

double KineticWithSpin(const DemState& s) {
  double ke = 0;
  for (int i = 0; i < s.size(); ++i) {
    ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    if (!s.wx.empty()) {
      double I = 0.4 * s.mass[i] * s.radius[i] * s.radius[i];
      ke += 0.5 * I * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
    }
  }
  return ke;
}

/// Contacts at the current positions: particle pairs (overlap > 0), floor and cylinder.
struct Geometry {
  long pair = 0, floor = 0, cylinder = 0;
  double virial = 0;  ///< [N m] sum over touching pairs of (x_j - x_i) . F_j (elastic normal part)
  double top = 0;     ///< [m] highest grain top
};

Geometry Contacts(const DemModel& m, const DemState& s) {
  Geometry g;
  const int N = s.size();
  // all pairs via a coarse grid (not the engine's list: independent count)
  const ContactLaw law = MakeContactLaw(m.grain);  // the engine's Hertz law for the virial
  const double h = 2.0 * kRmax;
  const int nxy = int(2 * kChamber / h) + 3;
  double top = 0;
  for (int i = 0; i < N; ++i) top = std::max(top, s.z[i] + s.radius[i]);
  g.top = top;
  const int nz = int(top / h) + 3;
  auto cell = [&](double x, double y, double z) {
    int a = std::clamp(int((x + kChamber) / h) + 1, 0, nxy - 1), b = std::clamp(int((y + kChamber) / h) + 1, 0, nxy - 1);
    int c = std::clamp(int(z / h) + 1, 0, nz - 1);
    return (long(c) * nxy + b) * nxy + a;
  };
  std::vector<std::vector<int>> grid(size_t(nxy) * nxy * nz);
  for (int i = 0; i < N; ++i) grid[cell(s.x[i], s.y[i], s.z[i])].push_back(i);
  for (int i = 0; i < N; ++i) {
    int a = std::clamp(int((s.x[i] + kChamber) / h) + 1, 0, nxy - 1), b = std::clamp(int((s.y[i] + kChamber) / h) + 1, 0, nxy - 1);
    int c = std::clamp(int(s.z[i] / h) + 1, 0, nz - 1);
    for (int dc = std::max(0, c - 1); dc <= std::min(nz - 1, c + 1); ++dc)
      for (int db = std::max(0, b - 1); db <= std::min(nxy - 1, b + 1); ++db)
        for (int da = std::max(0, a - 1); da <= std::min(nxy - 1, a + 1); ++da)
          for (int j : grid[(long(dc) * nxy + db) * nxy + da]) {
            if (j <= i) continue;
            double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i], dz = s.z[j] - s.z[i];
            double d = std::sqrt(dx * dx + dy * dy + dz * dz), delta = s.radius[i] + s.radius[j] - d;
            if (delta <= 0) continue;
            ++g.pair;
            double R_eff = s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]);
            double Fn = HertzElasticForce(HertzStiffness(law, R_eff, delta), delta);
            g.virial += Fn * d;  // r . F with F along r
          }
    if (s.z[i] < s.radius[i]) ++g.floor;
    if (std::hypot(s.x[i], s.y[i]) > kChamber - s.radius[i]) ++g.cylinder;
  }
  return g;
}

// ---- bed file: header, then per grain x y z r vx vy vz wx wy wz (round-trip precision)
void SaveBed(const std::string& path, const DemState& s) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "# burrow liggghts_compare bed: N x y z r vx vy vz wx wy wz [SI]\n%d\n", s.size());
  for (int i = 0; i < s.size(); ++i)
    std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", s.x[i], s.y[i], s.z[i],
                 s.radius[i], s.vx[i], s.vy[i], s.vz[i], s.wx[i], s.wy[i], s.wz[i]);
  std::fclose(f);
}

DemState LoadBed(const DemModel& m, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path + " (run 'prepare' first)");
  std::string line;
  std::getline(in, line);
  int n = 0;
  in >> n;
  DemState s;
  for (int i = 0; i < n; ++i) {
    double v[10];
    for (double& x : v) in >> x;
    AddParticle(m, s, v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
    s.wx[i] = v[7];
    s.wy[i] = v[8];
    s.wz[i] = v[9];
  }
  if (!in) throw std::runtime_error("truncated bed file " + path);
  return s;
}

int Prepare(const std::string& dir) {
  // Fast generation. With the real stiffness the time step is 0.18 us and a fall of a few cm takes
  // ~5e5 steps, so the bed is made with grains 1024x softer (G = 31 MPa: dt 32x larger, overlaps
  // < 0.6% of r at rest): random insertion at solid fraction 0.35, fall and settle at 1 g (saved
  // as bed_soft.txt); then G grows by 2^(1/10) every 100 steps up to the real 32 GPa, and a free
  // relaxation. The stiff bed still breathes after this (its contacts are ~1e-5 r deep): `relax`
  // finishes it (bench/liggghts_compare.sh runs relax 3000 3000, then relax 0 8000).
  const DemModel m1 = BuildDemModel(SceneSpec(kGravity));
  auto soft = [&](int halvings) {
    DemSpec sp = SceneSpec(kGravity);
    sp.grain = MaterialFromShearModulus(32e9 / std::ldexp(1.0, halvings), sp.grain.poisson, sp.grain.density,
                                        sp.grain.restitution, sp.grain.friction);
    return BuildDemModel(sp);
  };
  const DemModel m_soft = soft(10);
  BedSpec bed;
  bed.n_particles = kParticles;
  bed.chamber_radius = kChamber;
  bed.insertion_fraction = 0.35;
  bed.seed = 7;
  auto t0 = std::chrono::steady_clock::now();
  DemState s = InsertColumn(m_soft, bed);
  DemWorkspace ws;
  double M = 0, d = 0;
  for (int i = 0; i < s.size(); ++i) M += s.mass[i], d += 2 * s.radius[i] / s.size();
  DemRunOptions o;
  o.threads = 2;
  auto report = [&](const char* phase, const DemSummary& sum) {
    double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "%s step %lld: KE/(M g d) = %.3g, contacts %lld, rebuilds %lld, max overlap %.5f r, %.0f s\n",
                 phase, (long long)s.step, KineticWithSpin(s) / (M * kGravity * d), (long long)sum.contacts,
                 (long long)sum.rebuilds, sum.max_overlap_ratio, el);
  };
  auto check = [&](const DemSummary& sum) {
    if (sum.status != DemStatus::kOk) {
      std::fprintf(stderr, "prepare: %s\n", sum.BriefReport().c_str());
      std::exit(1);
    }
  };
  auto quench = [&]() {
    for (auto* v : {&s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz})
      for (double& x : *v) x *= 0.5;
    s.forces_valid = false;
  };
  const std::string soft_path = dir + "/bed_soft.txt";
  mkdir(dir.c_str(), 0755);
  if (std::ifstream(soft_path).good()) {
    s = LoadBed(m_soft, soft_path);  // the soft bed of an earlier prepare
    std::fprintf(stderr, "soft bed read from %s\n", soft_path.c_str());
  } else {
    // phase 1: soft grains, fall and settle at 1 g until the kinetic energy has decayed
    o.n_steps = 2000;
    for (int chunk = 0; chunk < 25; ++chunk) {
      DemSummary sum = DemAdvance(m_soft, s, ws, o);
      check(sum);
      report("soft", sum);
      if (chunk % 5 == 4) SortParticles(m_soft, s, ws, 2);
      if (chunk >= 8 && KineticWithSpin(s) / (M * kGravity * d) < 1e-5) break;
    }
    // phase 2: a short quench of the soft bed
    o.n_steps = 200;
    for (int chunk = 0; chunk < 10; ++chunk) {
      check(DemAdvance(m_soft, s, ws, o));
      quench();
    }
    SortParticles(m_soft, s, ws, 2);
    SaveBed(soft_path, s);
  }
  // phase 3: stiffen to the real grains gradually (G x 2^(1/10) every 100 steps, 10 doublings),
  // so that the bed follows quasi-statically; the contact damping takes the released energy
  // (a velocity quench here holds the strain in and the bed jumps when it is released)
  for (int q = 99; q >= 0; --q) {
    DemSpec sp = SceneSpec(kGravity);
    sp.grain = MaterialFromShearModulus(32e9 / std::pow(2.0, 0.1 * q), sp.grain.poisson, sp.grain.density,
                                        sp.grain.restitution, sp.grain.friction);
    const DemModel mk = q == 0 ? m1 : BuildDemModel(sp);
    s.forces_valid = false;
    o.n_steps = 100;
    DemSummary sum = DemAdvance(mk, s, ws, o);
    check(sum);
    if (q % 10 == 0) report(q == 0 ? "G 32 GPa" : "stiffen", sum);
  }
  // phase 4: free relaxation of the real bed
  o.n_steps = 2000;
  for (int chunk = 0; chunk < 3; ++chunk) {
    DemSummary sum = DemAdvance(m1, s, ws, o);
    check(sum);
    report("free", sum);
  }
  SortParticles(m1, s, ws, 2);
  s.id.assign(s.size(), 0);
  for (int i = 0; i < s.size(); ++i) s.id[i] = i;
  mkdir(dir.c_str(), 0755);
  SaveBed(dir + "/bed.txt", s);
  Geometry g = Contacts(m1, s);
  double core = 0;  // bulk density in [0.2, 0.6] of the top
  for (int i = 0; i < s.size(); ++i)
    if (s.z[i] >= 0.2 * g.top && s.z[i] < 0.6 * g.top) core += s.mass[i];
  double rho_b = core / (M_PI * kChamber * kChamber * 0.4 * g.top);
  std::printf("{\"particles\": %d, \"pair_contacts\": %ld, \"floor_contacts\": %ld, \"cylinder_contacts\": %ld, "
              "\"coordination_pairs\": %.3f, \"coordination_with_walls\": %.3f, \"bed_top_m\": %.5f, "
              "\"porosity_core\": %.4f, \"ke_ratio\": %.3g, \"steps\": %lld, \"dt_s\": %.6g}\n",
              s.size(), g.pair, g.floor, g.cylinder, 2.0 * g.pair / s.size(),
              (2.0 * g.pair + g.floor + g.cylinder) / s.size(), g.top, 1 - rho_b / m1.spec.grain.density,
              KineticWithSpin(s) / (M * kGravity * d), (long long)s.step, m1.dt);
  return 0;
}

// A last relaxation of a saved bed at the real stiffness: `steps` steps with the velocities scaled by
// 0.8 every 20 steps (overdamped: the stiff bed's contacts are ~1e-5 r deep, so any vibration
// opens them), then `free_steps` free steps; saves the bed again and reports its contacts.
int Relax(const std::string& dir, long steps, long free_steps) {
  const DemModel m = BuildDemModel(SceneSpec(kGravity));
  DemState s = LoadBed(m, dir + "/bed.txt");
  DemWorkspace ws;
  DemRunOptions o;
  o.threads = 2;
  double M = 0, d = 0;
  for (int i = 0; i < s.size(); ++i) M += s.mass[i], d += 2 * s.radius[i] / s.size();
  o.n_steps = 20;
  DemSummary sum;
  for (long n = 0; n < steps; n += 20) {
    sum = DemAdvance(m, s, ws, o);
    if (sum.status != DemStatus::kOk) return 1;
    for (auto* v : {&s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz})
      for (double& x : *v) x *= 0.8;
    s.forces_valid = false;
    if (n % 1000 == 0)
      std::fprintf(stderr, "relax quench step %ld: KE/(M g d) = %.3g, contacts %lld\n", n,
                   KineticWithSpin(s) / (M * kGravity * d), (long long)sum.contacts);
  }
  o.n_steps = 500;
  for (long n = 0; n < free_steps; n += 500) {
    sum = DemAdvance(m, s, ws, o);
    if (sum.status != DemStatus::kOk) return 1;
    std::fprintf(stderr, "relax free step %ld: KE/(M g d) = %.3g, contacts %lld\n", n,
                 KineticWithSpin(s) / (M * kGravity * d), (long long)sum.contacts);
  }
  SortParticles(m, s, ws, 2);
  SaveBed(dir + "/bed.txt", s);
  Geometry g = Contacts(m, s);
  std::printf("{\"relaxed_steps\": %ld, \"pair_contacts\": %ld, \"coordination_pairs\": %.3f, \"ke_ratio\": %.3g}\n",
              steps + free_steps, g.pair, 2.0 * g.pair / s.size(), KineticWithSpin(s) / (M * kGravity * d));
  return 0;
}

// LIGGGHTS data file and input deck with the same material, walls, time step, skin and gravity
// (dem_reference/liggghts_deck.h, shared with burrow export liggghts), plus this benchmark's
// diagnostics: rotational energy, contacts and the pair virial at the start and the end
int Export(const std::string& dir, long steps) {
  const DemModel m = BuildDemModel(SceneSpec(kGravity));
  DemState s = LoadBed(m, dir + "/bed.txt");
  Geometry g = Contacts(m, s);
  const double pad = 2e-3;
  LiggghtsBox box;
  box.lo[0] = box.lo[1] = -kChamber - pad;
  box.hi[0] = box.hi[1] = kChamber + pad;
  box.lo[2] = -pad;
  box.hi[2] = g.top + 10e-3;
  std::ofstream(dir + "/bed.data") << LiggghtsDataFile(s, m.spec.grain.density, box, "burrow liggghts_compare bed");
  std::ofstream in(dir + "/in.bench");
  in << "# LIGGGHTS 3.8 deck written by burrow bench/liggghts_compare (export): the same bed, material,\n"
        "# walls, time step and skin as burrow's run; the loop time of 'run' is the measurement.\n"
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
        "units si\nhard_particles yes\n"
        "read_data bed.data\n"
     << LiggghtsPhysics(m, m.spec.grain.friction) << LiggghtsIntegrator(m, 0.0)
     << "compute rke all erotate/sphere\n"
     << "compute cn all contact/atom\ncompute ncontact all reduce sum c_cn\n"
     << "compute sa all stress/atom pair\ncompute sv all reduce sum c_sa[1] c_sa[2] c_sa[3]\n"
     << "variable virial equal -(c_sv[1]+c_sv[2]+c_sv[3])\n"
     << "thermo_style custom step atoms ke c_rke c_ncontact v_virial\nthermo_modify lost ignore norm no\n"
     << "thermo " << std::max(1L, steps / 4) << "\n"
     << "run " << steps << "\n";
  std::printf("{\"pair_contacts\": %ld, \"floor_contacts\": %ld, \"cylinder_contacts\": %ld, \"virial_Nm\": %.9g, "
              "\"ke_J\": %.9g}\n",
              g.pair, g.floor, g.cylinder, g.virial, KineticWithSpin(s));
  return 0;
}

int Run(const std::string& dir, long steps, int threads, int repeats) {
  const DemModel m = BuildDemModel(SceneSpec(kGravity));
  const DemState saved = LoadBed(m, dir + "/bed.txt");
  for (int r = 0; r < repeats; ++r) {
    DemState s = saved;
    DemWorkspace ws;
    DemRunOptions o;
    o.threads = threads;
    o.n_steps = 0;  // set-up: contact list and forces (outside the timed loop, as LIGGGHTS' setup)
    DemSummary setup = DemAdvance(m, s, ws, o);
    Geometry g0 = Contacts(m, s);
    double ke0 = KineticWithSpin(s);
    o.n_steps = steps;
    DemSummary sum = DemAdvance(m, s, ws, o);
    if (sum.status != DemStatus::kOk) {
      std::fprintf(stderr, "run: %s\n", sum.BriefReport().c_str());
      return 1;
    }
    Geometry g1 = Contacts(m, s);
    std::printf("{\"engine\": \"burrow\", \"threads\": %d, \"steps\": %ld, \"particles\": %d, \"wall_s\": %.6g, "
                "\"particle_steps_per_s\": %.6g, \"contacts_start\": %lld, \"contacts_end\": %lld, "
                "\"wall_contacts_start\": %ld, \"virial_start_Nm\": %.9g, \"ke_start_J\": %.6g, \"ke_end_J\": %.6g, "
                "\"rebuilds\": %lld, \"max_overlap_ratio\": %.5g, \"growth\": %lld}\n",
                threads, steps, s.size(), sum.wall_time, double(steps) * s.size() / sum.wall_time,
                (long long)setup.contacts, (long long)sum.contacts, g0.floor + g0.cylinder, g0.virial, ke0,
                KineticWithSpin(s), (long long)sum.rebuilds, sum.max_overlap_ratio, (long long)sum.growth);
    (void)g1;
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "prepare" && argc == 3) return Prepare(argv[2]);
    if (cmd == "relax" && argc == 5) return Relax(argv[2], std::atol(argv[3]), std::atol(argv[4]));
    if (cmd == "export" && argc == 4) return Export(argv[2], std::atol(argv[3]));
    if (cmd == "run" && (argc == 5 || argc == 6))
      return Run(argv[2], std::atol(argv[3]), std::atoi(argv[4]), argc == 6 ? std::atoi(argv[5]) : 1);
    std::fprintf(stderr,
                 "usage: liggghts_compare prepare <dir> | relax <dir> <quench_steps> <free_steps> | export <dir> <steps> | "
                 "run <dir> <steps> <threads> [repeats]\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liggghts_compare: %s\n", e.what());
    return 1;
  }
}
