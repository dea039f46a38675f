#include "dem_reference/bed.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.h"
#include "dem_reference/contact.h"

namespace burrow::dem {
namespace {

// random sequential insertion: a coarse grid (cell edge h >= the largest diameter) of the
// particles placed so far in the cylinder of radius Rc and height H, for the overlap checks
class InsertionGrid {
 public:
  InsertionGrid(double Rc, double H, double h)
      : Rc_(Rc), h_(h), nxy_(int(2.0 * Rc / h) + 1), nz_(int(H / h) + 1), cells_(size_t(nxy_) * nxy_ * nz_) {}

  // true when a sphere of radius r at (x, y, z) overlaps no placed particle of s
  bool Free(const DemState& s, double x, double y, double z, double r) const {
    int c[3];
    Cell(x, y, z, c);
    for (int a = std::max(0, c[0] - 1); a <= std::min(nxy_ - 1, c[0] + 1); ++a)
      for (int b = std::max(0, c[1] - 1); b <= std::min(nxy_ - 1, c[1] + 1); ++b)
        for (int d = std::max(0, c[2] - 1); d <= std::min(nz_ - 1, c[2] + 1); ++d)
          for (int j : cells_[Index(a, b, d)]) {
            double dx = s.x[j] - x, dy = s.y[j] - y, dz = s.z[j] - z, rr = s.radius[j] + r;
            if (dx * dx + dy * dy + dz * dz < rr * rr) return false;
          }
    return true;
  }

  // records particle i placed at (x, y, z)
  void Add(int i, double x, double y, double z) {
    int c[3];
    Cell(x, y, z, c);
    cells_[Index(c[0], c[1], c[2])].push_back(i);
  }

 private:
  void Cell(double x, double y, double z, int* c) const {
    c[0] = std::clamp(int((x + Rc_) / h_), 0, nxy_ - 1);
    c[1] = std::clamp(int((y + Rc_) / h_), 0, nxy_ - 1);
    c[2] = std::clamp(int(z / h_), 0, nz_ - 1);
  }
  size_t Index(int a, int b, int d) const { return (size_t(d) * nxy_ + b) * nxy_ + a; }

  double Rc_, h_;
  int nxy_, nz_;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

DemState InsertColumn(const DemModel& model, const BedSpec& bed) {
  if (bed.n_particles <= 0) throw InputError("bed.n_particles = " + std::to_string(bed.n_particles) + ": must be > 0");
  if (!(bed.chamber_radius > 2.0 * model.spec.r_max))
    throw InputError("bed.chamber_radius = " + FormatValue(bed.chamber_radius) + " m: must be > 2 r_max");
  if (!(bed.insertion_fraction > 0.0 && bed.insertion_fraction <= 0.35))
    throw InputError("bed.insertion_fraction = " + FormatValue(bed.insertion_fraction) + ": must be in (0, 0.35]");
  std::mt19937_64 rng(bed.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double r0 = model.spec.r_min, r1 = model.spec.r_max;
  std::vector<double> radii(bed.n_particles);
  double volume = 0.0;
  for (double& r : radii) {
    r = r0 + (r1 - r0) * U(rng);
    volume += 4.0 / 3.0 * M_PI * r * r * r;
  }
  std::sort(radii.begin(), radii.end(), std::greater<double>());  // large first: fewer rejections
  const double Rc = bed.chamber_radius;
  const double H = volume / (bed.insertion_fraction * M_PI * Rc * Rc) + 2.0 * r1;
  InsertionGrid grid(Rc, H, 2.0 * r1);
  DemState s;
  for (double r : radii) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      // uniform in the disc of radius Rc - r, uniform in [r, H - r]
      double rho = (Rc - r) * std::sqrt(U(rng)), phi = 2.0 * M_PI * U(rng);
      double x = rho * std::cos(phi), y = rho * std::sin(phi), z = r + (H - 2.0 * r) * U(rng);
      if (!grid.Free(s, x, y, z, r)) continue;
      grid.Add(s.size(), x, y, z);
      AddParticle(model, s, x, y, z, r);
      placed = true;
    }
    if (!placed) throw InputError("bed: could not insert particle " + std::to_string(s.size()) + " without overlap");
  }
  return s;
}

double SpeedForImpactOverlap(const DemModel& model, double r, double overlap_ratio) {
  const double m = model.spec.grain.density * 4.0 / 3.0 * M_PI * r * r * r;
  const double delta = overlap_ratio * r;
  const Material& grain = model.spec.grain;
  double v = HertzImpactSpeed(MakeContactPair(grain, r, m, grain, r, m), delta);
  if (model.n_walls() > 0) v = std::min(v, HertzImpactSpeed(MakeWallPair(grain, r, m, model.spec.wall), delta));
  return v;
}

int CapSpeeds(DemState& s, double cap) {
  int slowed = 0;
  const double cap2 = cap * cap;
  for (int i = 0; i < s.size(); ++i) {
    double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
    if (v2 > cap2) {
      double f = cap / std::sqrt(v2);
      s.vx[i] *= f;
      s.vy[i] *= f;
      s.vz[i] *= f;
      ++slowed;
    }
  }
  if (slowed > 0) s.forces_valid = false;  // the dashpots depend on velocity
  return slowed;
}

double KineticEnergy(const DemState& s) {
  double ke = 0.0;
  for (int i = 0; i < s.size(); ++i)
    ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
  if (!s.wx.empty())
    for (int i = 0; i < s.size(); ++i)
      ke += 0.2 * s.mass[i] * s.radius[i] * s.radius[i] * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
  return ke;
}

double NetForceSum(const DemState& s) {
  double sum = 0.0;
  for (int i = 0; i < s.size(); ++i) sum += std::sqrt(s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i] + s.fz[i] * s.fz[i]);
  return sum;
}

BedSummary SettleColumn(const DemModel& model, const BedSpec& bed, DemState& s, DemWorkspace& ws, int threads) {
  BedSummary out;
  double M = 0.0, d_mean = 0.0;
  for (int i = 0; i < s.size(); ++i) M += s.mass[i], d_mean += 2.0 * s.radius[i] / s.size();
  const double* g = model.spec.gravity;
  const double g_abs = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  const double scale = M * std::max(g_abs, 1e-300) * d_mean;
  DemRunOptions o;
  o.threads = threads;
  // chunks of check_every steps: the stopping check (ignoring the first checks: at insertion
  // everything is at rest), the speed cap, and a spatial sort every sort_every steps
  const std::int64_t min_steps = 20 * bed.check_every;
  std::int64_t done = 0;
  bool stop = false;
  while (done < bed.max_steps && !stop) {
    o.n_steps = std::min(bed.check_every, bed.max_steps - done);
    DemSummary chunk = DemAdvance(model, s, ws, o);
    done += chunk.steps;
    out.run.steps += chunk.steps;
    out.run.rebuilds += chunk.rebuilds;
    out.run.growth += chunk.growth;
    out.run.wall_time += chunk.wall_time;
    out.run.contacts = chunk.contacts;
    out.run.max_overlap_ratio = std::max(out.run.max_overlap_ratio, chunk.max_overlap_ratio);
    out.run.status = chunk.status;
    out.run.message = chunk.message;
    if (chunk.status != DemStatus::kOk) break;
    out.ke_ratio = KineticEnergy(s) / scale;
    stop = s.step >= min_steps && out.ke_ratio < bed.ke_ratio_stop;
    if (bed.speed_cap > 0.0) CapSpeeds(s, bed.speed_cap);
    if (bed.sort_every > 0 && done % bed.sort_every == 0) SortParticles(model, s, ws, threads);
  }
  out.settled = stop;
  // bulk density in the core of the column, [0.2, 0.6] of the highest particle top, away from the
  // floor layering and the rough surface; bed height = total mass / (rho_b A)
  double top = 0.0;
  for (int i = 0; i < s.size(); ++i) top = std::max(top, s.z[i] + s.radius[i]);
  const double A = M_PI * bed.chamber_radius * bed.chamber_radius;
  double core_mass = 0.0, z_a = 0.2 * top, z_b = 0.6 * top;
  for (int i = 0; i < s.size(); ++i)
    if (s.z[i] >= z_a && s.z[i] < z_b) core_mass += s.mass[i];
  out.bulk_density = core_mass / (A * (z_b - z_a));
  out.bed_height = M / (out.bulk_density * A);
  out.porosity = 1.0 - out.bulk_density / model.spec.grain.density;
  out.coordination = 2.0 * double(out.run.contacts) / std::max(1, s.size());
  return out;
}

namespace {

// the static force on j from contact (i, j): elastic Hertz normal + Mindlin spring (no dashpots)
struct StaticContact {
  double f[3];      // [N] force on j
  double l[3];      // [m] branch vector x_j - x_i
  double p[3];      // [m] contact point
  double delta;     // [m] overlap
};

template <class Visit>
void ForEachContact(const DemModel& model, const DemState& s, Visit&& fn) {
  const ContactList& c = s.contacts;
  if (!c.valid || c.offset.size() != size_t(s.size()) + 1) return;
  const ContactLaw law = MakeContactLaw(model.grain);
  const bool tang = model.tangential && c.sx.size() == c.j.size();
  for (int i = 0; i < s.size(); ++i)
    for (int k = c.offset[i]; k < c.offset[i + 1]; ++k) {
      int j = c.j[k];
      double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i], dz = s.z[j] - s.z[i];
      double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      double delta = s.radius[i] + s.radius[j] - d;
      if (delta <= 0.0 || d <= 0.0) continue;
      double n[3] = {dx / d, dy / d, dz / d};
      double R_eff = s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]);
      const double xi[3] = {tang ? c.sx[k] : 0.0, tang ? c.sy[k] : 0.0, tang ? c.sz[k] : 0.0};
      const ContactForce f_i = StaticContactForce(law, R_eff, n[0], n[1], n[2], delta, tang ? xi : nullptr);
      StaticContact sc;
      sc.delta = delta;
      double arm = s.radius[i] - 0.5 * delta;
      const double xs[3] = {s.x[i], s.y[i], s.z[i]}, ls[3] = {dx, dy, dz}, f_j[3] = {-f_i.fx, -f_i.fy, -f_i.fz};
      for (int a = 0; a < 3; ++a) {
        sc.f[a] = f_j[a];
        sc.l[a] = ls[a];
        sc.p[a] = xs[a] + arm * n[a];
      }
      fn(i, j, sc);
    }
}

}  // namespace

std::vector<double> VerticalStressProfile(const DemModel& model, const DemState& s, double chamber_radius,
                                          const std::vector<double>& z_levels) {
  std::vector<double> sigma(z_levels.size(), 0.0);
  const double A = M_PI * chamber_radius * chamber_radius;
  ForEachContact(model, s, [&](int i, int j, const StaticContact& c) {
    for (size_t q = 0; q < z_levels.size(); ++q) {
      double zc = z_levels[q];
      if (s.z[i] < zc && s.z[j] >= zc) sigma[q] += c.f[2] / A;
      if (s.z[j] < zc && s.z[i] >= zc) sigma[q] -= c.f[2] / A;  // i is the upper one
    }
  });
  return sigma;
}

double MeanSphereVolume(double a, double b) {
  // E[pi/6 d^3] for d uniform in [a, b]
  if (b - a < 1e-15 * b) return M_PI / 6.0 * a * a * a;
  return M_PI / 6.0 * (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
}

DemState InsertZones(const DemModel& model, const std::vector<PrmZone>& zones, double Rc, double fraction,
                     std::uint32_t seed, std::vector<int>* zone_of_id) {
  if (zones.empty()) throw InputError("bed: no PRM zones to insert");
  if (!(fraction > 0.0 && fraction <= 0.35))
    throw InputError("dem.insertion_fraction = " + FormatValue(fraction) + ": must be in (0, 0.35]");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double r1 = 0.0, volume = 0.0;
  for (const auto& z : zones) {
    r1 = std::max(r1, 0.5 * z.d_max);
    volume += z.count * MeanSphereVolume(z.d_min, z.d_max);
  }
  const double H = volume / (fraction * M_PI * Rc * Rc) + 4.0 * r1;
  InsertionGrid grid(Rc, H, 2.0 * r1);  // cell edge = the largest diameter
  DemState s;
  if (zone_of_id) zone_of_id->clear();
  // outermost zone first (coarse grains), large grains first within a zone: fewer rejections
  for (int k = int(zones.size()) - 1; k >= 0; --k) {
    const PrmZone& zn = zones[k];
    std::vector<double> radii(zn.count);
    for (double& r : radii) r = 0.5 * (zn.d_min + (zn.d_max - zn.d_min) * U(rng));
    std::sort(radii.begin(), radii.end(), std::greater<double>());
    for (double r : radii) {
      double a = zn.r_inner > 0.0 ? zn.r_inner + r : 0.0, b = zn.r_outer - r;
      if (!(b > a)) throw InputError("bed: PRM zone " + std::to_string(k + 1) + " is narrower than its grains");
      bool placed = false;
      for (int attempt = 0; attempt < 200000 && !placed; ++attempt) {
        // uniform over the annulus area, uniform in height
        double rho = std::sqrt(a * a + (b * b - a * a) * U(rng)), phi = 2.0 * M_PI * U(rng);
        double x = rho * std::cos(phi), y = rho * std::sin(phi), z = r + (H - 2.0 * r) * U(rng);
        if (!grid.Free(s, x, y, z, r)) continue;
        grid.Add(s.size(), x, y, z);
        AddParticle(model, s, x, y, z, r);
        if (zone_of_id) zone_of_id->push_back(k);
        placed = true;
      }
      if (!placed)
        throw InputError("bed: could not insert particle " + std::to_string(s.size()) + " of PRM zone " +
                         std::to_string(k + 1) + " without overlap (lower dem.insertion_fraction)");
    }
  }
  return s;
}

BedMeasurement MeasureBed(const DemModel& model, const DemState& s, double Rc, const std::vector<PrmZone>& zones_in,
                          const MeasureOptions& opt) {
  BedMeasurement out;
  const int N = s.size();
  if (N == 0) return out;
  std::vector<PrmZone> zones = zones_in;
  if (zones.empty()) zones.push_back(PrmZone{0.0, Rc, 2.0 * model.spec.r_min, 2.0 * model.spec.r_max, N});
  const double* gv = model.spec.gravity;
  const double g = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
  const double A = M_PI * Rc * Rc;
  const double rho_s = model.spec.grain.density;
  double V_s = 0.0, r_max = 0.0, r_min = 1e300;
  for (int i = 0; i < N; ++i) {
    out.top_height = std::max(out.top_height, s.z[i] + s.radius[i]);
    V_s += 4.0 / 3.0 * M_PI * std::pow(s.radius[i], 3);
    r_max = std::max(r_max, s.radius[i]);
    r_min = std::min(r_min, s.radius[i]);
  }
  const double Rw = Rc - opt.wall_margin;
  // cell grid for the porosity sampling (cell edge = largest diameter)
  const double hc = 2.0 * r_max;
  const int nxy = int(2.0 * Rc / hc) + 3, nz = int(out.top_height / hc) + 3;
  std::vector<std::vector<int>> grid(size_t(nxy) * nxy * nz);
  auto cidx = [&](double v, double lo, int n) { return std::clamp(int((v - lo) / hc), 0, n - 1); };
  for (int i = 0; i < N; ++i)
    grid[(size_t(cidx(s.z[i], 0.0, nz)) * nxy + cidx(s.y[i], -Rc - hc, nxy)) * nxy + cidx(s.x[i], -Rc - hc, nxy)]
        .push_back(i);
  auto solid = [&](double x, double y, double z) {
    int cx = cidx(x, -Rc - hc, nxy), cy = cidx(y, -Rc - hc, nxy), cz = cidx(z, 0.0, nz);
    for (int c = std::max(0, cz - 1); c <= std::min(nz - 1, cz + 1); ++c)
      for (int b = std::max(0, cy - 1); b <= std::min(nxy - 1, cy + 1); ++b)
        for (int a = std::max(0, cx - 1); a <= std::min(nxy - 1, cx + 1); ++a)
          for (int j : grid[(size_t(c) * nxy + b) * nxy + a]) {
            double dx = s.x[j] - x, dy = s.y[j] - y, dz = s.z[j] - z;
            if (dx * dx + dy * dy + dz * dz < s.radius[j] * s.radius[j]) return true;
          }
    return false;
  };
  // porosity in the core region; the surface height needs the porosity and the region's top needs
  // the surface: start from the highest grain top, then refine twice
  double h = out.top_height;
  std::vector<double> zone_void, zone_all;
  for (int pass = 0; pass < 3; ++pass) {
    double z0 = opt.bottom_margin, z1 = std::min(h, out.top_height) - opt.top_margin;
    if (!(z1 > z0) || !(Rw > 0.0)) break;
    double sp = opt.sample_spacing > 0 ? opt.sample_spacing : 0.4 * r_min;
    double region = M_PI * Rc * Rc * (z1 - z0);
    sp = std::max(sp, std::cbrt(region / 4e6));
    std::mt19937_64 rng(opt.seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    zone_void.assign(zones.size(), 0.0);
    zone_all.assign(zones.size(), 0.0);
    double sec_void = 0.0, sec_all = 0.0;
    const int nx = int(2.0 * Rc / sp) + 1, nzs = int((z1 - z0) / sp) + 1;
    for (int c = 0; c < nzs; ++c)
      for (int b = 0; b < nx; ++b)
        for (int a = 0; a < nx; ++a) {
          // one jittered point per grid cell (stratified sampling, no aliasing with lattices)
          double x = -Rc + (a + U(rng)) * sp, y = -Rc + (b + U(rng)) * sp, z = z0 + (c + U(rng)) * sp;
          double rho = std::hypot(x, y);
          if (rho > Rc || z > z1) continue;
          bool is_void = !solid(x, y, z);
          sec_all += 1.0;
          if (is_void) sec_void += 1.0;
          if (rho > Rw) continue;
          size_t k = 0;
          while (k + 1 < zones.size() && rho > zones[k].r_outer) ++k;
          zone_all[k] += 1.0;
          if (is_void) zone_void[k] += 1.0;
        }
    double vsum = 0.0, asum = 0.0;
    for (size_t k = 0; k < zones.size(); ++k) vsum += zone_void[k], asum += zone_all[k];
    if (asum <= 0.0 || sec_all <= 0.0) break;
    out.porosity = vsum / asum;
    out.porosity_section = sec_void / sec_all;
    h = V_s / ((1.0 - out.porosity_section) * A);
  }
  out.zone_porosity.assign(zones.size(), -1.0);
  for (size_t k = 0; k < zone_all.size(); ++k)
    if (zone_all[k] > 0.0) out.zone_porosity[k] = zone_void[k] / zone_all[k];
  out.surface_height = h;
  out.bulk_density = (1.0 - out.porosity) * rho_s;

  // contacts: coordination, overlaps, stress tensor per slab, plane-crossing vertical stress
  const int L = std::max(1, opt.levels);
  const double dz = h / L;
  out.levels.assign(L, {});
  for (int q = 0; q < L; ++q) {
    out.levels[q].z = (q + 0.5) * dz;
    out.levels[q].depth = h - out.levels[q].z;
    out.levels[q].rho_b_g_depth = (1.0 - out.porosity_section) * rho_s * g * out.levels[q].depth;
  }
  const double core_z0 = opt.bottom_margin, core_z1 = h - opt.top_margin;
  auto in_core = [&](double x, double y, double z) { return std::hypot(x, y) <= Rw && z >= core_z0 && z <= core_z1; };
  std::vector<int> ncont(N, 0);
  std::vector<double> szz(L, 0.0), sxx(L, 0.0), syy(L, 0.0);
  std::int64_t contacts = 0;
  double sum_ratio = 0.0;
  ForEachContact(model, s, [&](int i, int j, const StaticContact& c) {
    ++contacts;
    ++ncont[i], ++ncont[j];
    double ratio = c.delta / std::min(s.radius[i], s.radius[j]);
    sum_ratio += ratio;
    out.max_overlap_ratio = std::max(out.max_overlap_ratio, ratio);
    if (std::hypot(c.p[0], c.p[1]) <= Rw && c.p[2] >= 0.0 && c.p[2] < h) {
      int q = std::min(L - 1, int(c.p[2] / dz));
      sxx[q] += c.f[0] * c.l[0];
      syy[q] += c.f[1] * c.l[1];
      szz[q] += c.f[2] * c.l[2];
    }
    for (int q = 0; q < L; ++q) {
      double zc = out.levels[q].z;
      if (s.z[i] < zc && s.z[j] >= zc) out.levels[q].sigma_v_plane += c.f[2] / A;
      if (s.z[j] < zc && s.z[i] >= zc) out.levels[q].sigma_v_plane -= c.f[2] / A;
    }
  });
  out.coordination = 2.0 * double(contacts) / N;
  out.mean_overlap_ratio = contacts > 0 ? sum_ratio / contacts : 0.0;
  int n_core = 0, rattlers = 0;
  long core_contacts = 0;
  for (int i = 0; i < N; ++i)
    if (in_core(s.x[i], s.y[i], s.z[i])) {
      ++n_core;
      core_contacts += ncont[i];
      if (ncont[i] < 2) ++rattlers;
    }
  out.coordination_core = n_core > 0 ? double(core_contacts) / n_core : 0.0;
  out.rattler_fraction = n_core > 0 ? double(rattlers) / n_core : 0.0;
  const double V_slab = M_PI * Rw * Rw * dz;
  // the chamber wall: Hertz grain-wall normal force (R* = r, as the engine), radial stress per slab
  const ContactLaw lw = MakeContactLaw(model.wall);
  const CylinderWall chamber{0.0, 0.0, Rc};
  std::vector<double> wall_force(L, 0.0);
  for (int i = 0; i < N; ++i) {
    const double delta = CylinderOverlap(chamber, s.x[i], s.y[i], s.z[i], s.radius[i]).delta;
    if (delta > 0.0 && s.z[i] < h + s.radius[i]) {
      int q = std::clamp(int(s.z[i] / dz), 0, L - 1);
      wall_force[q] += HertzElasticForce(HertzStiffness(lw, s.radius[i], delta), delta);
    }
  }
  // weight above each level
  for (int q = 0; q < L; ++q) {
    double m_above = 0.0;
    for (int i = 0; i < N; ++i)
      if (s.z[i] >= out.levels[q].z) m_above += s.mass[i];
    auto& lv = out.levels[q];
    lv.sigma_v_weight = g * m_above / A;
    lv.sigma_v = szz[q] / V_slab;
    lv.sigma_h = 0.5 * (sxx[q] + syy[q]) / V_slab;
    lv.sigma_r_wall = wall_force[q] / (2.0 * M_PI * Rc * dz);
  }
  double k0 = 0.0, k0w = 0.0;
  int nk = 0, nkw = 0;
  out.stress_ratio_min = 1e300;
  out.stress_ratio_max = -1e300;
  for (const auto& lv : out.levels) {
    if (lv.z < 0.25 * h || lv.z > 0.75 * h) continue;
    if (lv.sigma_v > 0.0) k0 += lv.sigma_h / lv.sigma_v, ++nk;
    if (lv.sigma_v_plane > 0.0) k0w += lv.sigma_r_wall / lv.sigma_v_plane, ++nkw;
    if (lv.rho_b_g_depth > 0.0) {
      double r = lv.sigma_v_plane / lv.rho_b_g_depth;
      out.stress_ratio_min = std::min(out.stress_ratio_min, r);
      out.stress_ratio_max = std::max(out.stress_ratio_max, r);
    }
  }
  out.K0 = nk > 0 ? k0 / nk : 0.0;
  out.K0_wall = nkw > 0 ? k0w / nkw : 0.0;
  if (out.stress_ratio_min > out.stress_ratio_max) out.stress_ratio_min = out.stress_ratio_max = 0.0;
  return out;
}

}  // namespace burrow::dem
