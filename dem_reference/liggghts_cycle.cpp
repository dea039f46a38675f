#include "dem_reference/liggghts_cycle.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/cycle_rules.h"
#include "common/error.h"
#include "dem_reference/stl.h"

namespace burrow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The sampled servo closes this fraction of the force error per chunk for the soil's secant stiffness
// of the peak test. Reloading a soil is stiffer than its secant to the peak (with 0.5 the servo
// oscillates on scenes/liggghts_cycle.toml's bed: F_S,r 0.07-0.8 N from chunk to chunk in SE); the
// discrete servo is stable for a tangent stiffness up to 2 / kServoFraction = 10 times the secant.
constexpr double kServoFraction = 0.2;
// Each chunk the wall's velocity moves this fraction of the way to the servo's (a wall with
// inertia): with the chunk means of F_S,r scattering by +-50 % (0.3-1.2 N in SE on that bed) the
// servo's own velocity would pass the settling test on a single high chunk. With the lag the loop
// is stable for a tangent stiffness up to 6 / kServoFraction = 30 times the secant.
constexpr double kVelocityLag = 0.5;
// Once the shaft can touch the grains the IP runs this many forces.txt windows at a time, Q_S,max the
// largest of the shaft's window means at the runs' ends. Every run's set-up costs a fraction of a
// second with the meshes (one run per window over the whole IP made it three times slower than
// --stage ip's single run); every 20th window's mean gave a third of the largest window mean.
constexpr int kIpWindowsPerRun = 2;

std::string N(double v) { return FormatValue(v); }

// clamp(e, +-m) as a LIGGGHTS formula of the variable `e` (no min/max functions in 3.8, no unary
// minus needed)
std::string Clamp(const std::string& e, double m) {
  const std::string M = N(m);
  return "(v_" + e + "*(abs(v_" + e + ")<=" + M + ")+" + M + "*(v_" + e + ">" + M + ")-" + M + "*(v_" + e + "+" + M +
         "<0))";
}

// "a*(c)+b*(1-(c))" in immediate form: the deck's if-free min/max of two expressions
std::string Pick(const std::string& cond, const std::string& a, const std::string& b) {
  return "(" + cond + ")*(" + a + ")+(1-(" + cond + "))*(" + b + ")";
}

// The initial penetration (ip.install = "ip"): forces.txt as the IP deck writes it, one run while the
// shaft is above the grains, then runs of kIpWindowsPerRun forces.txt windows, Q_S,max the largest
// shaft window mean at their ends.
void IpText(std::ostringstream& d, const Scene& sc, const ProbeDimensions& dims, const LiggghtsCycleInput& in) {
  const double z_shaft_bot = ConeHeight(dims) + dims.tip_length + dims.neck_length;
  const int Ki = in.ip_sample_every, E = in.ip_output_every;
  if (Ki < 1 || E % Ki != 0) throw InputError("LIGGGHTS cycle deck: the IP output interval must be a multiple of its sampling");
  d << "# forces.txt as the IP deck writes it (parts shaft, neck, tip, cone), the loads sampled every " << Ki
    << " steps\n# (out_every must stay a multiple of " << Ki << ")\n"
    << "variable ip_step0 equal $(step)\n"
    << "fix forces all ave/time " << Ki << " $(v_out_every/" << Ki << ") ${out_every} v_t v_z_cone f_shaft[1] f_shaft[2] "
       "f_shaft[3] f_neck[1] f_neck[2] f_neck[3] f_tip[1] f_tip[2] f_tip[3] f_cone[1] f_cone[2] f_cone[3] file forces.txt\n"
    << "thermo_style custom step atoms ke\nthermo_modify lost warn norm no\nthermo 1000\n";

  // ---- IP: one run while the shaft is above the grains, then runs of kIpWindowsPerRun forces.txt
  // windows, Q_S,max the largest shaft window mean at their ends
  const double r_max = 0.5 * in.grain_diameter_max;
  const long free_steps =
      std::max(0L, long(std::floor((in.start_above_surface + z_shaft_bot - 2.0 * r_max) / (sc.ip.velocity * in.dt))));
  d << "\n# ---- initial penetration at ip.velocity = " << N(sc.ip.velocity)
    << " m/s: one run while the shaft is a grain or more above the surface, then\n"
       "# runs of " << kIpWindowsPerRun << " forces.txt windows; Q_S,max = the largest shaft window mean at their ends\n"
    << "print \"burrow: ip starts at step ${ip_step0}: surface ${surface} m, cone point ${z_start} m\"\n"
    << "variable ip_a equal $(" << Pick("ceil(step/v_out_every)*v_out_every-step<v_ip_steps",
                                        "ceil(step/v_out_every)*v_out_every-step", "v_ip_steps")
    << ")\nvariable ip_n equal $(floor((v_ip_steps-v_ip_a)/v_out_every))\n"
    << "variable ip_r equal $(v_ip_steps-v_ip_a-v_ip_n*v_out_every)\nvariable ip_k equal 0\n"
    << "run ${ip_a} post no\n"
    << "variable ip_free equal $(" << Pick("floor(" + std::to_string(free_steps) + "/v_out_every)<v_ip_n",
                                           "floor(" + std::to_string(free_steps) + "/v_out_every)", "v_ip_n")
    << ")\nrun $(v_ip_free*v_out_every) pre no post no\nvariable ip_k equal ${ip_free}\n"
    << "label ip_loop\nif \"$(v_ip_k>=v_ip_n) == 1\" then \"jump SELF ip_rest\"\n"
    << "variable ip_m equal $(" << Pick("v_ip_n-v_ip_k<" + std::to_string(kIpWindowsPerRun), "v_ip_n-v_ip_k",
                                        std::to_string(kIpWindowsPerRun)) << ")\n"
    << "run $(v_ip_m*v_out_every) pre no post no\n"
    << "variable QSmax equal $(" << Pick("f_forces[5]>v_QSmax", "f_forces[5]", "v_QSmax") << ")\n"
    << "variable ip_k equal $(v_ip_k+v_ip_m)\njump SELF ip_loop\nlabel ip_rest\nrun ${ip_r} pre no post no\n"
    << "print \"burrow: ip done at step $(step)\"\n"
    << "variable vz_tip equal 0\nvariable vz_sh equal 0\nunfix forces\n"
    << "print \"burrow: ip Q_S_max ${QSmax}\"\n";
}

// Wished in place (ip.install = "wished_in_place"; burrow's InstallProbeInPlace): the closed probe
// stands with its cone point at ${z_start}; every grain that overlaps a part (the distance from its
// centre to the part's solid below its radius, in the frame of the cone point) is deleted, then the
// bed settles around the probe in runs of kWipSettleRun steps until E_kin / (M |g| d_mean) <
// dem.settle_ke_ratio after at least 2 of them, or dem.settle_max_steps have run. No Q_S,max.
void WishedInPlaceText(std::ostringstream& d, const Scene& sc, const ProbeDimensions& dims,
                       const LiggghtsCycleInput& in) {
  constexpr int kWipSettleRun = 2000;
  const double h = ConeHeight(dims), Rc = dims.cone_radius, R_S = dims.shaft_radius;
  const double z_tip_top = h + dims.tip_length, z_sb = z_tip_top + dims.neck_length;
  // the distance from the grain's centre to a vertical cylinder's solid, squared, against r^2
  auto cylinder = [&](double R, double lo, double hi) {
    return "((v_wip_rho-" + N(R) + ")*(v_wip_rho>" + N(R) + "))^2+((" + N(lo) + "-v_wip_z)*(v_wip_z<" + N(lo) +
           ")+(v_wip_z-" + N(hi) + ")*(v_wip_z>" + N(hi) + "))^2<c_wip_r^2";
  };
  const double L2 = Rc * Rc + h * h;
  d << "\n# ---- wished in place (ip.install = wished_in_place): the closed probe stands with its cone point " << N(sc.ip.depth)
    << " m\n# below the surface; every grain overlapping a part is deleted (the distance from its centre to the part's\n"
       "# solid below its radius), then the bed settles around the probe (burrow's InstallProbeInPlace)\n"
    << "print \"burrow: wished in place at step $(step): surface ${surface} m, cone point ${z_start} m\"\n"
    << "compute wip_r all property/atom radius\n"
    << "variable wip_rho atom sqrt(x*x+y*y)\nvariable wip_z atom z-${z_start}\n"
    << "variable wip_shaft atom \"" << cylinder(R_S, z_sb, z_sb + dims.shaft_length) << "\"\n"
    << "variable wip_tip atom \"" << cylinder(Rc, h, z_tip_top) << "\"\n";
  std::string parts = "v_wip_shaft||v_wip_tip||v_wip_cone";
  if (z_sb > z_tip_top + GeometryTolerance(dims)) {
    d << "variable wip_neck atom \"" << cylinder(Rc, z_tip_top, z_sb) << "\"\n";
    parts += "||v_wip_neck";
  }
  // the cone: inside it, or within r of its flank from the point (0, 0) to the rim (R_c, h) (its base
  // is the tip anchor's bottom)
  d << "variable wip_t atom v_wip_rho*" << N(Rc / L2) << "+v_wip_z*" << N(h / L2) << "\n"
    << "variable wip_tc atom v_wip_t*(v_wip_t>0)*(v_wip_t<1)+(v_wip_t>=1)\n"
    << "variable wip_cone atom \"(v_wip_z>=0)*(v_wip_z<=" << N(h) << ")*(v_wip_rho*" << N(h) << "<=v_wip_z*" << N(Rc)
    << ")||(v_wip_rho-v_wip_tc*" << N(Rc) << ")^2+(v_wip_z-v_wip_tc*" << N(h) << ")^2<c_wip_r^2\"\n";
  if (dims.cone_tilts) {
    d << "variable wip_ball atom \"v_wip_rho^2+(v_wip_z-" << N(h) << ")^2<(" << N(Rc) << "+c_wip_r)^2\"\n";
    parts += "||v_wip_ball";
  }
  d << "variable wip_gone atom \"" << parts << "\"\n"
    << "# the count in thermo makes the radii current for the group's evaluation\n"
    << "compute wip_count all reduce sum v_wip_gone\nthermo_style custom step atoms c_wip_count\n"
    << "thermo_modify lost warn norm no\n"
    << "run 0 post no\nvariable wip_before equal $(count(all))\n"
    << "group wip_gone variable wip_gone\ndelete_atoms group wip_gone compress yes\n"
    << "print \"burrow: wished in place: removed $(v_wip_before-count(all)) of ${wip_before} grains\"\n";
  d << "# the settling: E_kin / (M |g| d_mean) < " << N(sc.dem.settle_ke_ratio) << " (dem.settle_ke_ratio) after at least "
    << 2 * kWipSettleRun << " steps, at most " << sc.dem.settle_max_steps << " (dem.settle_max_steps)\n"
    << "compute wip_ke all ke\n" << (in.rotation_free ? "compute wip_ke_rot all erotate/sphere\n" : "")
    << "compute wip_r_mean all reduce ave c_wip_r\n"
    << "variable wip_ke_ratio equal (c_wip_ke" << (in.rotation_free ? "+c_wip_ke_rot" : "") << ")/(mass(all)*"
    << N(sc.gravity.g) << "*2*c_wip_r_mean)\n"
    << "thermo_style custom step atoms ke v_wip_ke_ratio\nthermo_modify lost warn norm no\nthermo " << kWipSettleRun
    << "\nrun 0 post no\nvariable wip_step0 equal $(step)\n"
    << "label wip_settle\nrun " << kWipSettleRun << " pre no post no\n"
    << "if \"$(step-v_wip_step0) >= " << 2 * kWipSettleRun << " && ${wip_ke_ratio} < " << N(sc.dem.settle_ke_ratio)
    << "\" then \"jump SELF wip_settled\"\n"
    << "if \"$(step-v_wip_step0) >= " << sc.dem.settle_max_steps << "\" then \"jump SELF wip_not_settled\"\n"
    << "jump SELF wip_settle\n"
    << "label wip_not_settled\nprint \"burrow: wished in place not settled: E_kin ratio ${wip_ke_ratio} after "
       "$(step-v_wip_step0) steps\"\njump SELF wip_end\n"
    << "label wip_settled\nprint \"burrow: wished in place settled after $(step-v_wip_step0) steps: E_kin ratio "
       "${wip_ke_ratio}\"\n"
    << "label wip_end\nthermo_style custom step atoms ke\nthermo_modify lost warn norm no\nthermo 1000\n";
}

}  // namespace

void ValidateLiggghtsCycle(const Scene& sc, int staves) {
  if (sc.ip.install != "ip" && sc.ip.install != "wished_in_place")
    throw InputError("ip.install = " + sc.ip.install + ": the LIGGGHTS cycle deck installs the probe by the initial "
                     "penetration or wishes it in place (allowed: ip, wished_in_place)");
  if (sc.probe.cone_motion != "translate" && sc.probe.cone_motion != "tilt")
    throw InputError("probe.cone_motion = " + sc.probe.cone_motion + ": allowed: translate, tilt");
  if (sc.cycle.cycles != 1)
    throw InputError("cycle.cycles = " + std::to_string(sc.cycle.cycles) +
                     ": the LIGGGHTS cycle deck runs one cycle (allowed: 1)");
  if (staves < 4 || staves > 64)
    throw InputError("--staves = " + std::to_string(staves) + ": must be in [4, 64]");
}

LiggghtsCycleDeck LiggghtsCycleText(const Scene& sc, const LiggghtsCycleInput& in) {
  ValidateLiggghtsCycle(sc, in.staves);
  const CycleSpec& cy = sc.cycle;
  const ProbeDimensions dims = DimensionsOf(sc.probe);
  const double h_cone = ConeHeight(dims), dt = in.dt;
  const double R_S = dims.shaft_radius, R_c = dims.cone_radius;
  LiggghtsCycleDeck out;
  out.staves = in.staves;
  const int Kc = in.cycle_sample_every;
  if (Kc < 1) throw InputError("LIGGGHTS cycle deck: the loads' sampling interval must be >= 1 step");
  out.chunk = Kc * int(std::max(1.0, std::round(sc.dem.load_filter_time / dt / Kc)));
  out.servo_velocity = cy.peak_velocity;
  out.peak_expansion = sc.dem.peak_expansion;
  out.max_stage_chunks = long(std::ceil(sc.dem.max_stage_time / (out.chunk * dt)));
  out.advance_limit = AdvanceLimit(cy, 2.0 * R_c);
  {
    // chunks to travel `distance` at `velocity`, the last chunk landing on the end; at most the timeout
    const double T = out.chunk * dt;
    auto chunks_to = [&](double distance, double velocity) {
      return std::min(out.max_stage_chunks, long(std::ceil(distance / (velocity * T) * (1.0 - 1e-12))));
    };
    out.peak_test_chunks = 2 * long(std::ceil(sc.dem.peak_expansion * R_S / (cy.peak_velocity * T) * (1.0 - 1e-12)));
    const double overshoot = out.servo_velocity * T;  // an expansion limit is tested after the chunk that passes it
    out.stage_max_chunks = {out.max_stage_chunks,
                            chunks_to(out.advance_limit, cy.tip_velocity),
                            out.max_stage_chunks,
                            chunks_to(cy.ER_S_max * R_S + overshoot, cy.contraction_velocity),
                            chunks_to(out.advance_limit, cy.retraction_velocity),
                            chunks_to(cy.ER_T_max * R_c + overshoot, cy.contraction_velocity)};
  }
  out.parts = {"shaft", "neck", "tip", "cone"};
  const bool wip = sc.ip.install == "wished_in_place";
  const int S = in.staves;
  const std::string TC = N(out.chunk * dt), C = std::to_string(out.chunk), DT = N(dt);

  // ---- meshes, cone point at z = 0 (moved to ${z_start} by the deck)
  const double z_tip_bot = h_cone, z_tip_top = h_cone + dims.tip_length;
  const double z_shaft_bot = z_tip_top + dims.neck_length, z_shaft_top = z_shaft_bot + dims.shaft_length;
  // the neck reaches into the closed shaft by the tip's advance limit and one shaft radius more, so
  // that it slides out of the shaft as the tip advances (burrow's neck stretches) and back in SR
  out.neck_hidden = std::min(dims.shaft_length, out.advance_limit + R_S);
  const int arc = std::max(1, in.mesh_segments / S);
  std::vector<double> c(S), s(S);
  for (int k = 0; k < S; ++k) {
    const double a0 = 2 * kPi * k / S, a1 = 2 * kPi * (k + 1) / S, am = 0.5 * (a0 + a1);
    c[k] = std::cos(am), s[k] = std::sin(am);
    const std::string sh = "shaft_" + std::to_string(k + 1), tp = "tip_" + std::to_string(k + 1);
    out.files.push_back({"meshes/" + sh + ".stl", StlText(MeshStave(R_S, z_shaft_bot, z_shaft_top, a0, a1, arc), sh)});
    out.files.push_back({"meshes/" + tp + ".stl", StlText(MeshStave(R_c, z_tip_bot, z_tip_top, a0, a1, arc), tp)});
  }
  {
    ProbePose pose;
    pose.z_cone_point = 0.0;
    pose.z_shaft_bottom = z_shaft_bot;
    for (const ProbePart& part : MakeProbeParts(dims, pose, ProbeRates{}))
      if (part.kind == ProbePartKind::Cone)
        out.files.push_back({"meshes/cone.stl", StlText(MeshPart(part, in.mesh_segments), "cone")});
    // the neck, a cylinder of the cone's radius from the tip anchor's top into the shaft (also when
    // probe.neck_length is 0: it slides out of the shaft in TPO)
    ProbePart neck;
    neck.kind = ProbePartKind::Neck;
    neck.n_vertices = 4;
    neck.rho = {0.0, R_c, R_c, 0.0};
    neck.z = {z_tip_top, z_tip_top, z_shaft_bot + out.neck_hidden, z_shaft_bot + out.neck_hidden};
    neck.rho_max = R_c, neck.z_min = z_tip_top, neck.z_max = z_shaft_bot + out.neck_hidden;
    out.files.push_back({"meshes/neck.stl", StlText(MeshPart(neck, in.mesh_segments), "neck")});
  }
  auto staves = [&](const std::string& anchor) {
    std::vector<std::string> v;
    for (int k = 1; k <= S; ++k) v.push_back(anchor + "_" + std::to_string(k));
    return v;
  };
  const auto shaft = staves("shaft"), tip = staves("tip");
  for (const auto& m : shaft) out.meshes.push_back(m);
  out.meshes.push_back("neck");
  for (const auto& m : tip) out.meshes.push_back(m);
  out.meshes.push_back("cone");

  std::ostringstream d;
  // the IP's solid anchors (fewer meshes: each mesh costs reductions over the ranks every step)
  {
    ProbePose pose;
    pose.z_cone_point = 0.0;
    pose.z_shaft_bottom = z_shaft_bot;
    for (const ProbePart& part : MakeProbeParts(dims, pose, ProbeRates{}))
      if (part.kind == ProbePartKind::Shaft || part.kind == ProbePartKind::Tip) {
        const std::string name = ProbePartName(part.kind);
        out.files.push_back({"meshes/" + name + ".stl", StlText(MeshPart(part, in.mesh_segments), name)});
      }
  }
  d << "\n# ---- the closed probe for the " << (wip ? "settling around it (wished in place)" : "IP")
    << ": shaft, neck, tip anchor and cone as solid meshes; type 3 = probe material\n";
  for (const char* m : {"shaft", "neck", "tip", "cone"})
    d << "fix " << m << " all mesh/surface/stress file meshes/" << m << ".stl type 3 move 0 0 ${z_start}\n";
  d << "fix probe all wall/gran model hertz tangential history mesh n_meshes 4 meshes shaft neck tip cone limitForce on\n";

  // ---- variables. A LIGGGHTS 3.8 variable that is redefined is deleted and appended, which shifts the
  // index of every variable defined after it, and runs with "pre no" keep the indices the fixes
  // looked up: so every variable a fix names is defined first and never redefined; the state that
  // changes between chunks comes after them and is read by name inside formulas only.
  auto sum = [&](const std::vector<std::string>& ms, const std::string& comp) {
    std::string e;
    for (const auto& m : ms) e += (e.empty() ? "" : "+") + std::string("f_") + m + comp;
    return e;
  };
  // sum of coefficient x term with the signs outside the products (no "*-" in the formulas)
  auto signed_term = [&](bool first, double coef, const std::string& term) {
    std::string sign = coef < 0 ? "-" : (first ? "" : "+");
    return sign + term + "*" + N(std::abs(coef));
  };
  auto radial = [&](const std::vector<std::string>& ms) {
    std::string e;
    for (int k = 0; k < S; ++k)
      e += signed_term(k == 0, c[k], "f_" + ms[k] + "[1]") + signed_term(false, s[k], "f_" + ms[k] + "[2]");
    return "0-(" + e + ")";
  };
  d << "# loads [N]: the grains' radial force on each anchor (sum over its staves along their mid-angles),\n"
       "# the vertical force on the shaft (Q_S) and on everything below it (Q_T), the cone's lateral force\n"
    << "variable F_S equal " << radial(shaft) << "\n"
    << "variable F_T equal " << radial(tip) << "\n"
    << "variable Q_S equal " << sum(shaft, "[3]") << "\n"
    << "variable Q_T equal f_neck[3]+" << sum(tip, "[3]") << "+f_cone[3]\n"
    << "variable F_x equal f_cone[1]\n";
  d << "variable absF_x equal abs(f_cone[1])\n";
  d << "# [s] the run's loop time so far (the cost probe, cycle_probe_chunks > 0)\nvariable loop_time equal cpu\n";
  d << "# radial velocities [m/s]: kinematic (kin_) plus the force servo (srv_), both constant over a chunk\n"
    << "variable vr_S equal v_kin_S+v_srv_S\nvariable vr_T equal v_kin_T+v_srv_T\n"
    << "variable vz_S equal v_vz_sh\nvariable vz_T equal v_vz_tip\nvariable zero equal 0\n";
  const double period = OscillationPeriod(cy);
  const bool oscillates = period > 0.0, tilts = dims.cone_tilts;
  if (oscillates) {
    // the cone point's lateral velocity in TPO: -v for oscillation_left, +v for oscillation_right,
    // -v for oscillation_back, repeated (DemCycleMachine::OscillationVelocity), every step
    const std::string L = N(cy.oscillation_left), LR = N(cy.oscillation_left + cy.oscillation_right);
    d << "# the cone's lateral oscillation (" << sc.probe.cone_motion << "): the point at -v " << L << " s, +v "
      << N(cy.oscillation_right) << " s, -v " << N(cy.oscillation_back) << " s\n"
      << "variable t_osc equal (step-v_osc_step0)*" << DT << "\n"
      << "variable tau equal v_t_osc-" << N(period) << "*floor(v_t_osc/" << N(period) << ")\n"
      << "variable vx_point equal v_osc*" << N(cy.oscillation_velocity) << "*(2*(v_tau>=" << L << ")*(v_tau<" << LR
      << ")-1)\n";
    // the point's offset: over whole periods and within the period
    const double v = cy.oscillation_velocity;
    const double drift = v * (cy.oscillation_right - cy.oscillation_left - cy.oscillation_back);
    d << "variable x_point equal " << N(v) << "*((v_tau<" << L << ")*(0-v_tau)+(v_tau>=" << L << ")*(v_tau<" << LR
      << ")*(v_tau-" << N(2.0 * cy.oscillation_left) << ")+(v_tau>=" << LR << ")*(0"
      << signed_term(false, cy.oscillation_right - cy.oscillation_left, "1") << "-(v_tau-" << LR << ")))"
      << (drift != 0.0 ? signed_term(false, drift, "floor(v_t_osc/" + N(period) + ")") : "") << "\n";
    if (tilts) {
      // the cone turns about the centre of its base (its ball), carried down by the linear move: the
      // point's offset x = h sin(tilt) follows the schedule, so d tilt / dt = v_x / (h cos(tilt))
      // (MakeProbeParts)
      d << "variable vx_cone equal 0\n"
        << "variable om_cone equal v_vx_point/(" << N(h_cone) << "*sqrt(1-(v_x_point/" << N(h_cone) << ")^2))\n";
    } else {
      d << "variable vx_cone equal v_vx_point\n";
    }
  } else {
    d << "variable vx_cone equal 0\n" << (tilts ? "variable om_cone equal 0\n" : "");
  }
  for (int k = 0; k < S; ++k) {
    d << "variable vx_" << shaft[k] << " equal 0" << signed_term(false, c[k], "v_vr_S") << "\nvariable vy_" << shaft[k]
      << " equal 0" << signed_term(false, s[k], "v_vr_S") << "\n";
    d << "variable vx_" << tip[k] << " equal 0" << signed_term(false, c[k], "v_vr_T") << "\nvariable vy_" << tip[k]
      << " equal 0" << signed_term(false, s[k], "v_vr_T") << "\n";
  }
  d << "variable t equal step*" << DT << "\n"
    << "variable z_cone equal ${z_start}-" << N(sc.ip.velocity) << "*(step-v_ip_step0)*" << DT << "\n"
    << "# cycle.txt columns: the state at the chunk's start, the loads' chunk means\n"
       "variable o_stage equal v_stage\nvariable o_ER_S equal v_u_S/" << N(R_S) << "\nvariable o_ER_T equal v_u_T/"
    << N(R_c) << "\nvariable o_tip_advance equal v_adv_T\nvariable o_shaft_advance equal v_adv_S\n"
       "variable o_W_tot equal v_W_tot\n"
    << "variable o_F_S equal f_cyc[1]\nvariable o_F_T equal f_cyc[2]\nvariable o_Q_T equal f_cyc[3]\n"
       "variable o_Q_S equal f_cyc[4]\n";

  // ---- the state (redefined between chunks; after every variable a fix names)
  d << "# ---- the stage machine's state (redefined between chunks)\n";
  for (const char* v : {"kin_S", "srv_S", "ctl_S", "Fapp_S", "kin_T", "srv_T", "ctl_T", "Fapp_T", "osc", "fail", "u_S",
                        "u_T", "adv_T", "adv_S", "W_SE", "W_TP", "W_TO", "W_TAE", "W_SC", "W_SR", "W_TAC", "W_tot",
                        "stage", "nchunk", "mF_S", "mF_T", "mQ_T", "mQ_S", "QSmax", "Fpk", "pkn", "held", "cycle_step0"})
    d << "variable " << v << " equal 0\n";
  d << "variable gain_S equal 0\nvariable gain_T equal 0\nvariable osc_step0 equal 0\n"
    << "variable vz_tip equal " << N(wip ? 0.0 : -sc.ip.velocity) << "\nvariable vz_sh equal "
    << N(wip ? 0.0 : -sc.ip.velocity) << "\n";

  // ---- motion and the IP's output
  d << "fix move_shaft all move/mesh mesh shaft linear/variable v_zero v_zero v_vz_S\n"
       "fix move_tip all move/mesh mesh tip linear/variable v_zero v_zero v_vz_T\n"
       "fix move_neck all move/mesh mesh neck linear/variable v_zero v_zero v_vz_T\n"
       "fix move_cone all move/mesh mesh cone linear/variable v_vx_cone v_zero v_vz_T\n";
  if (tilts)  // superposed on the linear move: the origin (the base's centre) moves with it
    d << "fix tilt_cone all move/mesh mesh cone rotate/variable origin 0 0 $(v_z_start+" << N(h_cone)
      << ") axis 0 -1 0 omega v_om_cone\n";
  if (wip)
    WishedInPlaceText(d, sc, dims, in);
  else
    IpText(d, sc, dims, in);
  // the anchors as staves where the solid anchors stopped (the grains' tangential history with the
  // probe restarts: the wall fix is made again)
  d << "\n# ---- the anchors as " << S << " staves each (closed wedges of 2 pi / " << S
    << "), moved radially along their mid-angles: LIGGGHTS\n# cannot deform a mesh. They replace the solid anchors "
       "where the IP left them.\n"
    << (wip ? std::string("variable z_now equal ${z_start}\n")
            : "variable z_now equal $(v_z_start-" + N(sc.ip.velocity) + "*v_ip_steps*" + DT + ")\n")
    << "unfix move_shaft\nunfix move_tip\nunfix probe\nunfix shaft\nunfix tip\n";
  for (const auto& m : out.meshes)
    if (m != "neck" && m != "cone")
      d << "fix " << m << " all mesh/surface/stress file meshes/" << m << ".stl type 3 move 0 0 ${z_now}\n";
  d << "fix probe all wall/gran model hertz tangential history mesh n_meshes " << out.meshes.size() << " meshes";
  for (const auto& m : out.meshes) d << " " << m;
  d << " limitForce on\n";
  for (int k = 0; k < S; ++k) {
    d << "fix move_" << shaft[k] << " all move/mesh mesh " << shaft[k] << " linear/variable v_vx_" << shaft[k] << " v_vy_"
      << shaft[k] << " v_vz_S\n";
    d << "fix move_" << tip[k] << " all move/mesh mesh " << tip[k] << " linear/variable v_vx_" << tip[k] << " v_vy_"
      << tip[k] << " v_vz_T\n";
  }
  // F_S,r,peak as burrow's PeakCurve::peak: the largest mean over dem.peak_steady_window of ER_S, at
  // the peak test's constant velocity K chunks (all of the expansion's chunks if it has fewer). The
  // window's fix runs from here (a fix defined later gets no samples in runs without set-up, "pre
  // no"); the peak test takes its value once K of its own chunks have run.
  const long pk_chunks = long(std::ceil(out.peak_expansion * R_S / (cy.peak_velocity * out.chunk * dt) * (1.0 - 1e-12)));
  const long K_pk = std::clamp(std::lround(sc.dem.peak_steady_window * R_S / (cy.peak_velocity * out.chunk * dt)), 1L,
                               std::max(1L, pk_chunks));
  const std::string Kpk = std::to_string(K_pk);
  d << "# the stage machine's chunk means (loads sampled every " << Kc << " steps): f_cyc[1..5] = F_S F_T Q_T Q_S |F_x|\n"
    << "fix cyc all ave/time " << Kc << " " << out.chunk / Kc << " " << C << " v_F_S v_F_T v_Q_T v_Q_S v_absF_x\n"
    << "# the peak test's window: the mean of the last " << Kpk << " chunk means of F_S\n"
    << "fix pkwin all ave/time " << Kc << " " << out.chunk / Kc << " " << C << " v_F_S ave window " << Kpk << "\n"
    << "# cycle.txt: step, t [s], stage (0 IP and peak test, 1-6 SE..TAC), ER_S, ER_T [-], F_S_r, F_Tcyl_r, Q_T,\n"
       "# Q_S [N], tip and shaft advance [m], W_tot [J]\n"
    << "fix cyc_out all ave/time " << C << " 1 " << C
    << " v_t v_o_stage v_o_ER_S v_o_ER_T v_o_F_S v_o_F_T v_o_Q_T v_o_Q_S v_o_tip_advance v_o_shaft_advance v_o_W_tot"
       " file cycle.txt\n"
    << "# to the next multiple of the chunk (probe at rest), so that f_cyc holds each chunk's mean\n"
    << "run $(ceil(step/" << C << ")*" << C << "-step) post no\n";

  // ---- the per-chunk update: the servos' velocities for the next chunk from the last chunk's mean
  // force, the run, the means, the works of eqs. (1)-(6) booked by stage (WorkRates, cycle_rules.h)
  // and the displacements
  std::string servo;
  for (const char* a : {"S", "T"}) {
    const std::string A = a;
    servo += "variable e equal $(v_gain_" + A + "*(v_Fapp_" + A + "-v_mF_" + A + "))\n";
    // half-way from the last chunk's velocity to the servo's: the wall's inertia, which keeps a chunk's
    // force noise (force chains against the staves) from driving the velocity and the settling test
    servo += "variable srv_" + A + " equal $(v_ctl_" + A + "*(v_srv_" + A + "+" + N(kVelocityLag) + "*(" +
             Clamp("e", out.servo_velocity) + "-v_srv_" + A + ")))\n";
  }
  const std::string run = servo + "run " + C + " pre no post no\n" +
                          "variable mF_S equal $(f_cyc[1])\nvariable mF_T equal $(f_cyc[2])\nvariable mQ_T equal "
                          "$(f_cyc[3])\nvariable mQ_S equal $(f_cyc[4])\n";
  const std::string update =
      "variable u_S equal $(v_u_S+(v_kin_S+v_srv_S)*" + TC + ")\nvariable u_T equal $(v_u_T+(v_kin_T+v_srv_T)*" + TC +
      ")\nvariable adv_T equal $(v_adv_T-v_vz_tip*" + TC + ")\nvariable adv_S equal $(v_adv_S-v_vz_sh*" + TC +
      ")\nvariable nchunk equal $(v_nchunk+1)\n";
  const std::string osc_v = N(cy.oscillation_velocity);
  auto power = [&](char motion) -> std::string {
    switch (motion) {
      case 'S': return "abs(v_mF_S*(v_kin_S+v_srv_S))";
      case 'T': return "abs(v_mF_T*(v_kin_T+v_srv_T))";
      case 'P': return "abs(v_mQ_T*v_vz_tip)";
      case 'L': return "v_osc*" + osc_v + "*f_cyc[5]";
      default: return "abs(v_mQ_S*v_vz_sh)";  // 'R' retraction
    }
  };
  auto book = [&](std::initializer_list<std::pair<const char*, char>> terms) {
    std::string t;
    for (const auto& [w, motion] : terms)
      t += std::string("variable ") + w + " equal $(v_" + w + "+" + power(motion) + "*" + TC + ")\n";
    return t + "variable W_tot equal $(v_W_SE+v_W_TP+v_W_TO+v_W_TAE+v_W_SC+v_W_SR+v_W_TAC)\n";
  };
  // (Q_T: the variable the stage record reports; TPO's is the one C3 tests, QT_end)
  auto stage_end = [&](const char* name, const std::string& Q_T = "mQ_T") {
    return std::string("label ") + name + "_end\nprint \"burrow: stage " + name +
           " end ${end} step $(step) t $((step-v_cycle_step0)*" + DT +
           ") u_S ${u_S} u_T ${u_T} F_S_r ${mF_S} F_Tcyl_r ${mF_T} Q_T ${" + Q_T + "} Q_S ${mQ_S} tip_advance ${adv_T}"
           " shaft_advance ${adv_S} W_tot ${W_tot} W_SE ${W_SE} W_TP ${W_TP} W_TO ${W_TO} W_TAE ${W_TAE} W_SC ${W_SC}"
           " W_SR ${W_SR} W_TAC ${W_TAC}\"\n"
           "if \"$(v_fail) == 1\" then \"jump SELF cycle_stop\"\n";
  };
  const std::string timeout = "if \"$(v_nchunk>=" + std::to_string(out.max_stage_chunks) +
                              ") == 1\" then \"variable end string timeout\" \"variable fail equal 1\" \"jump SELF ";
  auto begin = [&](int k, const char* name) {
    return "variable stage equal " + std::to_string(k) + "\nvariable nchunk equal 0\nprint \"burrow: stage " + name +
           " starts at step $(step)\"\n";
  };

  // ---- peak test
  const double u_pk = out.peak_expansion * R_S, v_pk = cy.peak_velocity;
  // the shaft's outward velocity for the next chunk: cycle.peak_velocity, the last chunk landing on u_pk
  const std::string pk_out =
      "variable kin_S equal $(" + Pick("(" + N(u_pk) + "-v_u_S)>=" + N(v_pk) + "*" + TC, N(v_pk), "(" + N(u_pk) + "-v_u_S)/" + TC) +
      ")\n";
  d << "if \"${cycle_probe_chunks} > 0\" then \"jump SELF cycle_probe\"\n";
  d << "\n# ---- F_S,r,peak: the shaft expands at cycle.peak_velocity = " << N(v_pk) << " m/s to ER_S = dem.peak_expansion = "
    << N(out.peak_expansion) << "\n# (no steadiness test); the peak is the largest mean of F_S,r over dem.peak_steady_window = "
    << N(sc.dem.peak_steady_window) << " of ER_S\n# (" << Kpk << " chunks, or all of the expansion's if it has fewer). It runs in place "
       "and the shaft\n# contracts back at the same velocity (burrow's DEM expands a copy of the state)\n"
    << "label PK_loop\n" << pk_out << run << update << "variable pkn equal $(v_pkn+1)\n"
    << "variable Fpk equal $(" << Pick("v_pkn<" + Kpk, "0", Pick("v_pkn==" + Kpk + "||f_pkwin>v_Fpk", "f_pkwin", "v_Fpk")) << ")\n"
    << "if \"$(v_u_S>=" << N(u_pk) << "*(1-1e-9)) == 1\" then \"jump SELF PK_back\"\njump SELF PK_loop\n"
    << "label PK_back\nunfix pkwin\nprint \"burrow: peak test F_S_r_peak ${Fpk} ER_S $(v_u_S/" << N(R_S) << ")\"\n"
    << "label PKB_loop\nvariable kin_S equal $(0-(" << Pick("v_u_S>=" + N(v_pk) + "*" + TC, N(v_pk), "v_u_S/" + TC)
    << "))\n" << run << update << "if \"$(v_u_S<=1e-12) == 1\" then \"jump SELF PK_done\"\njump SELF PKB_loop\n"
    << "label PK_done\nvariable kin_S equal 0\nvariable u_S equal 0\n"
    << "if \"$(v_Fpk<=0) == 1\" then \"variable end string no_peak\" \"jump SELF cycle_stop\"\n"
    // ShaftAnchorTarget (cycle_rules.h): target_fraction x F_S,r,peak
    << "variable F_S_target equal $(" << N(cy.target_fraction) << "*v_Fpk)\n"
    // the servos' gains: kServoFraction of the force error closed per chunk for the soil's secant
    // stiffness at the peak test's end (the tip anchor's scaled by its wall area)
    << "variable K_S equal $(v_Fpk/" << N(u_pk) << ")\nvariable gain_S equal $(" << N(kServoFraction) << "/(v_K_S*" << TC << "))\n"
    << "variable gain_T equal $(" << N(kServoFraction) << "/(v_K_S*" << N((R_c * dims.tip_length) / (R_S * dims.shaft_length)) << "*" << TC
    << "))\n"
    << "print \"burrow: targets F_S_r_peak ${Fpk} F_S_r_target ${F_S_target} Q_S_max ${QSmax}\"\n"
    << "variable cycle_step0 equal $(step)\nvariable adv_T equal 0\nvariable adv_S equal 0\n";

  // ---- force-controlled increments (SE on the shaft, TAE on the tip anchor): ForceIncrements and
  // IncrementSettling of cycle_rules.h, the settling polled per chunk on the chunk's mean velocity
  auto increments = [&](const std::string& name, const char* a, const std::string& target, double R, double ER_max,
                        const char* reached, const char* limit, std::initializer_list<std::pair<const char*, char>> works) {
    const std::string A = a, inc = std::to_string(cy.increments), sv = N(cy.settle_velocity);
    std::string t;
    t += "if \"$(v_mF_" + A + ">=v_" + target + ") == 1\" then \"variable end string " + reached + "\" \"jump SELF " +
         name + "_end\"\n";
    t += "variable inc_step equal $((v_" + target + "-v_mF_" + A + ")/" + inc + ")\nvariable inc equal 1\n";
    t += "variable Fapp_" + A + " equal $(v_mF_" + A + "+v_inc_step)\nvariable ctl_" + A + " equal 1\n";
    t += "variable vpk equal 0\nvariable nsamp equal 0\n";
    t += std::string("label ") + name + "_loop\n" + run + update + book(works);
    t += "if \"$(v_u_" + A + "/" + N(R) + ">" + N(ER_max) + ") == 1\" then \"variable end string " + limit +
         "\" \"jump SELF " + name + "_end\"\n";
    t += "variable vch equal $(v_kin_" + A + "+v_srv_" + A + ")\nvariable nsamp equal $(v_nsamp+1)\n";
    t += "variable vpk equal $(" + Pick("v_vch>v_vpk", "v_vch", "v_vpk") + ")\n";
    t += "if \"$(v_nsamp>=" + std::to_string(IncrementSettling::kMinSteps) + "&&v_vch<" + sv + "&&v_vch<v_vpk&&(v_vpk>=" +
         sv + "||v_vch<0.5*v_vpk)) == 1\" then \"jump SELF " + name + "_next\"\n";
    t += timeout + name + "_end\"\njump SELF " + name + "_loop\n";
    t += std::string("label ") + name + "_next\n";
    t += "if \"$(v_inc>=" + inc + ") == 1\" then \"variable end string " + reached + "\" \"jump SELF " + name + "_end\"\n";
    t += "variable inc equal $(v_inc+1)\nvariable Fapp_" + A + " equal $(v_" + target + "-(" + inc +
         "-v_inc)*v_inc_step)\n";
    t += "variable vpk equal 0\nvariable nsamp equal 0\njump SELF " + name + "_loop\n";
    return t;
  };

  d << "\n# ---- SE: shaft anchor under force control in cycle.increments = " << cy.increments
    << " steps to F_S,r,target; C1, C2 (ER_S > " << N(cy.ER_S_max) << ")\n"
    << begin(1, "SE") << increments("SE", "S", "F_S_target", R_S, cy.ER_S_max, "C1", "C2", {{"W_SE", 'S'}})
    << stage_end("SE");

  // ---- TPO
  const std::string lim = N(out.advance_limit), vp = N(cy.tip_velocity);
  // C3 and the tip target's Q_T (PeriodMean): oscillating, the mean of the chunks' Q_T over each
  // completed period, C3 tested as one completes; otherwise the chunk's mean at every chunk
  const std::string mu_p = N(sc.probe.friction);
  // (the chunk joins the period's mean before C2 and C4 can end the stage: the last chunk counts)
  std::string period_sum, C3, QT_end;
  if (oscillates) {
    const std::string P = N(period);
    period_sum = "variable qsum equal $(v_qsum+v_mQ_T*" + TC + ")\nvariable qtime equal $(v_qtime+" + TC + ")\n" +
                 "variable qdone equal $(v_qtime>=" + P + "-0.5*" + TC + ")\n" +
                 "if \"$(v_qdone) == 1\" then \"variable qmean equal $(v_qsum/v_qtime)\" \"variable qfull equal 1\" "
                 "\"variable qsum equal 0\" \"variable qtime equal 0\"\n";
    C3 = "if \"$(v_qdone==1&&" + mu_p + "*v_mF_S-v_qmean<0) == 1\" then \"variable end string C3\" \"jump SELF TPO_end\"\n";
    QT_end = "if \"$(v_qfull) == 1\" then \"variable QT_end equal ${qmean}\" elif \"$(v_qtime>0) == 1\" "
             "\"variable QT_end equal $(v_qsum/v_qtime)\" else \"variable QT_end equal ${mQ_T}\"\n";
  } else {
    C3 = "if \"$(" + mu_p + "*v_mF_S-v_mQ_T<0) == 1\" then \"variable end string C3\" \"jump SELF TPO_end\"\n";
    QT_end = "variable QT_end equal ${mQ_T}\n";
  }
  d << "\n# ---- TPO: neck, tip anchor and cone down at cycle.tip_velocity = " << vp
    << " m/s, the cone oscillating; the shaft's servo\n# holds F_S,r,target; C2, C4 (tip advance " << lim
    << " m = cycle.advance_max cone diameters), C3 (mu_p F_S,r < Q_T)\n"
    << begin(2, "TPO") << "variable Fapp_S equal ${F_S_target}\nvariable ctl_S equal 1\n"
    << "variable osc equal " << (oscillates ? 1 : 0) << "\nvariable osc_step0 equal $(step)\n"
    << "variable qsum equal 0\nvariable qtime equal 0\nvariable qmean equal 0\nvariable qfull equal 0\n"
    << "label TPO_loop\nvariable vz_tip equal $(0-(" << Pick("(" + lim + "-v_adv_T)>=" + vp + "*" + TC, vp,
                                                              "(" + lim + "-v_adv_T)/" + TC)
    << "))\n" << run << update << book({{"W_SE", 'S'}, {"W_TP", 'P'}, {"W_TO", 'L'}}) << period_sum
    << "if \"$(v_u_S/" << N(R_S) << ">" << N(cy.ER_S_max) << ") == 1\" then \"variable end string C2\" \"jump SELF TPO_end\"\n"
    << "if \"$(v_adv_T>=" << lim << "*(1-1e-9)) == 1\" then \"variable end string C4\" \"jump SELF TPO_end\"\n"
    << C3 << timeout << "TPO_end\"\njump SELF TPO_loop\n"
    << "label TPO_end\nvariable vz_tip equal 0\nvariable osc equal 0\nvariable ctl_S equal 0\n" << QT_end
    << (oscillates ? "print \"burrow: cone point offset at the end of TPO $(v_x_point) m\"\n" : "")
    << stage_end("TPO", "QT_end").substr(std::string("label TPO_end\n").size())
    << "if \"$(v_adv_T<" << N(1e-3 * 2.0 * R_c) << ") == 1\" then \"variable end string no_advance\" \"jump SELF cycle_stop\"\n";

  // ---- TAE
  d << "\n# ---- TAE: shaft held; tip anchor under force control to F_Tcyl,r,target = (Q_S,max + Q_T at the end of\n"
       "# TPO) / soil.friction (TipAnchorTarget); C5, C6 (ER_T > " << N(cy.ER_T_max) << ")\n"
    << begin(3, "TAE") << "variable F_T_target equal $((v_QSmax+v_QT_end)/" << N(sc.soil.friction) << ")\n"
    << "print \"burrow: tip target F_Tcyl_r_target ${F_T_target} Q_T_end ${QT_end} Q_S_max ${QSmax}\"\n"
    << increments("TAE", "T", "F_T_target", R_c, cy.ER_T_max, "C5", "C6", {{"W_TAE", 'T'}}) << stage_end("TAE");

  // the tip anchor's servo holds its target in SC and SR, held at its limit once ER_T reaches ER_T_max
  const std::string hold = "if \"$(v_held==0&&v_u_T/" + N(R_c) + ">=" + N(cy.ER_T_max) +
                           "*(1-1e-9)) == 1\" then \"variable held equal 1\" \"variable ctl_T equal 0\"\n";
  const std::string vc = N(cy.contraction_velocity), vr = N(cy.retraction_velocity);
  d << "\n# ---- SC: the shaft contracts at cycle.contraction_velocity = " << vc
    << " m/s to its radius (C7); the tip anchor's servo holds its target\n"
    << begin(4, "SC") << "variable Fapp_T equal ${F_T_target}\nvariable ctl_T equal 1\n"
    << "label SC_loop\n" << hold << "variable kin_S equal $(0-(" << Pick("v_u_S>=" + vc + "*" + TC, vc, "v_u_S/" + TC)
    << "))\n" << run << update << book({{"W_SC", 'S'}, {"W_TAE", 'T'}})
    << "if \"$(v_u_S<=1e-12) == 1\" then \"variable end string C7\" \"jump SELF SC_end\"\n"
    << timeout << "SC_end\"\njump SELF SC_loop\nlabel SC_end\nvariable kin_S equal 0\nvariable u_S equal 0\n"
    << stage_end("SC").substr(std::string("label SC_end\n").size());

  d << "\n# ---- SR: the shaft down at cycle.retraction_velocity = " << vr
    << " m/s until it has advanced as far as the tip (C8);\n# C9 (soil.friction F_Tcyl,r < Q_S) is the failure anchor_slip\n"
    << begin(5, "SR") << "label SR_loop\n" << hold << "variable vz_sh equal $(0-("
    << Pick("(v_adv_T-v_adv_S)>=" + vr + "*" + TC, vr, "(v_adv_T-v_adv_S)/" + TC) << "))\n"
    << run << update << book({{"W_SR", 'R'}, {"W_TAE", 'T'}})
    << "if \"$(v_adv_S>=v_adv_T*(1-1e-9)) == 1\" then \"variable end string C8\" \"jump SELF SR_end\"\n"
    << "if \"$(" << N(sc.soil.friction) << "*v_mF_T-v_mQ_S<0) == 1\" then \"variable end string anchor_slip\" \"variable fail equal 1\" \"jump SELF SR_end\"\n"
    << timeout << "SR_end\"\njump SELF SR_loop\nlabel SR_end\nvariable vz_sh equal 0\nvariable ctl_T equal 0\n"
    << stage_end("SR").substr(std::string("label SR_end\n").size());

  d << "\n# ---- TAC: the tip anchor contracts at cycle.contraction_velocity to its radius (C10)\n"
    << begin(6, "TAC") << "variable ctl_T equal 0\nlabel TAC_loop\nvariable kin_T equal $(0-("
    << Pick("v_u_T>=" + vc + "*" + TC, vc, "v_u_T/" + TC) << "))\n"
    << run << update << book({{"W_TAC", 'T'}})
    << "if \"$(v_u_T<=1e-12) == 1\" then \"variable end string C10\" \"jump SELF TAC_end\"\n"
    << timeout << "TAC_end\"\njump SELF TAC_loop\nlabel TAC_end\nvariable kin_T equal 0\nvariable u_T equal 0\n"
    << stage_end("TAC").substr(std::string("label TAC_end\n").size())
    << "print \"burrow: cycle done at step $(step)\"\njump SELF cycle_end\n"
    << "label cycle_stop\nprint \"burrow: cycle stopped ${end} at step $(step)\"\n"
    << "label cycle_end\nvariable kin_S equal 0\nvariable kin_T equal 0\nvariable ctl_S equal 0\nvariable ctl_T equal 0\n"
    << "# the cone's mesh where the cycle left it (its point's offset: the oscillation's end; run 0 moves nothing)\n"
    << "unfix cyc_out\nunfix cyc\ndump cone_end all mesh/stl 1 cone_end*.stl cone\nrun 0\nundump cone_end\n"
    << "jump SELF deck_end\n";

  // ---- the cost probe: chunks of the peak test's expansion, timed. `cpu` (the run's loop time) is
  // read at each chunk's last step by a fix. LIGGGHTS 3.8 refuses it between runs, gives 0 until the
  // run's first thermo output and in every run with "pre no" (measured): so each chunk is a run with
  // its set-up (not in the loop time) and thermo prints twice per chunk
  d << "\n# ---- the cost probe (-var cycle_probe_chunks N): N chunks of the peak test's expansion with every mesh,\n"
       "# each chunk's loop time from cpu at its last step; prints the time per step and stops\n"
    << "label cycle_probe\nthermo " << out.chunk / 2 << "\nfix probe_time all ave/time " << C << " 1 " << C
    << " v_loop_time\nvariable probe_s equal 0\nvariable probe_k0 equal $(step)\n"
    << "label probe_loop\nvariable probe_k loop ${cycle_probe_chunks}\n" << pk_out << "run " << C << " post no\n"
    << update
    << "variable probe_s equal $(v_probe_s+f_probe_time)\n"
    << "print \"burrow: cycle probe chunk ${probe_k} of ${cycle_probe_chunks}: " << C
    << " steps in $(f_probe_time) s\"\nnext probe_k\njump SELF probe_loop\n"
    << "print \"burrow: cycle probe " << out.meshes.size() << " meshes $(count(all)) grains $(step-v_probe_k0) steps "
       "loop time ${probe_s} s: $(v_probe_s/(step-v_probe_k0)) s per step (wall, on this run's ranks)\"\n"
    << "label deck_end\n";
  out.text = d.str();
  return out;
}

}  // namespace burrow::dem
