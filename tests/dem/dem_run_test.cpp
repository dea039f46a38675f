// The DEM's stage runner (dem_reference/dem_run.h) on a tiny scene (~240 grains, a 6 mm probe):
// it never prints, reports progress through its callback, stops with status "interrupted" when the
// stop callback asks (in the bed's settling after a checkpoint, in the IP with the bed from the
// cache, in the cycle after a checkpoint that a resumed run continues bit for bit), and returns the
// summary JSON with the ROM's summary type.
#include "dem_reference/dem_run.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <unistd.h>

#include "common/error.h"

namespace burrow::dem {
namespace {

namespace fs = std::filesystem;

const char* const kTiny =
    "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
    "stiffness_scale = 1e-2\nsize_ratio = 1.2\ninsertion_fraction = 0.3\nthreads = 1\n"
    "[probe]\ncone_diameter = 0.006\nshaft_diameter = 0.0065\nshaft_length = 0.005\n"
    "neck_length = 0.001\ntip_length = 0.005\n[ip]\ndepth = 0.018\nvelocity = 0.4\n";

class DemRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("burrow_dem_run_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static inline fs::path dir_;
  const Scene scene_ = LoadSceneFromString(kTiny, "tiny").scene;
  const BedSetup setup_ = MakeBedSetup(scene_);
  std::string cache() const { return (dir_ / "cache" / (KeyHex(setup_.key) + ".bed")).string(); }
};

TEST_F(DemRunTest, BedNeverPrintsAndReportsThroughItsCallback) {
  DemRunnerOptions o;
  o.threads = 1;
  o.cache_file = cache();
  std::vector<DemProgress> seen;
  o.progress = [&](const DemProgress& p) { seen.push_back(p); };
  int ready = 0;
  o.bed_ready = [&](const Bed&) { ++ready; };
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  DemRunResult r = RunDemStages(scene_, setup_, o);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_TRUE(r.status == RunStatus::Ok || r.status == RunStatus::PorosityOffTarget) << r.status;
  EXPECT_EQ(r.stages_run, std::vector<std::string>{"bed"});
  EXPECT_EQ(ready, 1);
  EXPECT_TRUE(r.bed_measured);
  EXPECT_EQ(r.bed_source, "settled");
  EXPECT_EQ(r.json["engine"], "dem");
  EXPECT_EQ(r.json["status"], RunStatusName(r.status));
  EXPECT_EQ(r.json["bed"]["source"], "settled");
  EXPECT_EQ(r.json["solver"]["stages_run"], nlohmann::json({"bed"}));
  EXPECT_EQ(r.summary.engine, "dem");
  EXPECT_EQ(r.summary.status, r.status);
  EXPECT_TRUE(fs::exists(cache()));
  bool note = false, status = false;
  for (const auto& p : seen) {
    note = note || (p.kind == DemProgress::Kind::kNote && p.text.find("dem: settling") != std::string::npos);
    status = status || (p.kind == DemProgress::Kind::kStatus && p.stage == DemStage::kBed);
  }
  EXPECT_TRUE(note);
  EXPECT_TRUE(status);
}

TEST_F(DemRunTest, StopInTheBedWritesACheckpointAndSaysInterrupted) {
  DemRunnerOptions o;
  o.threads = 1;  // no cache: the bed settles
  o.checkpoint_file = (dir_ / "checkpoint.bed").string();
  int checks = 0;
  o.progress = [&](const DemProgress& p) { checks += p.kind == DemProgress::Kind::kStatus; };
  o.stop = [&] { return checks >= 3; };
  DemRunResult r = RunDemStages(scene_, setup_, o);
  EXPECT_EQ(r.status, RunStatus::Interrupted);
  EXPECT_TRUE(IsInterrupted(r.status));
  EXPECT_EQ(r.bed_status, BedStatus::kInterrupted);
  EXPECT_FALSE(r.bed_measured);
  EXPECT_EQ(r.json["status"], "interrupted");
  EXPECT_EQ(r.json["bed"]["status"], "interrupted");
  EXPECT_EQ(r.json["bed"]["checkpoint"], o.checkpoint_file);
  EXPECT_TRUE(fs::exists(o.checkpoint_file));
  EXPECT_EQ(checks, 3);  // stopped at the first check after the request
}

TEST_F(DemRunTest, StopInTheIpWithTheCachedBedSaysInterrupted) {
  DemRunnerOptions o;
  o.threads = 1;
  o.cache_file = cache();
  o.last_stage = DemStage::kIp;
  if (!fs::exists(cache())) {  // this test alone: fill the cache
    DemRunnerOptions fill = o;
    fill.last_stage = DemStage::kBed;
    RunDemStages(scene_, setup_, fill);
  }
  int chunks = 0;
  o.progress = [&](const DemProgress& p) { chunks += p.kind == DemProgress::Kind::kStatus && p.stage == DemStage::kIp; };
  o.stop = [&] { return chunks >= 2; };
  DemRunResult r = RunDemStages(scene_, setup_, o);
  EXPECT_EQ(r.bed_source, "cache");
  EXPECT_EQ(r.status, RunStatus::Interrupted);
  EXPECT_EQ(chunks, 2);
  EXPECT_TRUE(r.ip_ran);
  EXPECT_EQ(r.ip_steps, 4000);  // two chunks
  EXPECT_EQ(r.stages_run, (std::vector<std::string>{"bed", "ip"}));
  EXPECT_LT(r.json["ip"]["depth"].get<double>(), scene_.ip.depth);
  EXPECT_NE(r.json["message"].get<std::string>().find("initial penetration"), std::string::npos);
  EXPECT_EQ(r.summary.status, RunStatus::Interrupted);
  EXPECT_FALSE(r.cycle_ran);
}

// ---- the cycle's checkpoint -----------------------------------------------------------------------
// The tiny scene's cycle with the probe wished in place (~12k steps), far-field freezing on (the
// frozen set and its reference cylinder carry over a checkpoint), a checkpoint every chunk, a
// time-series spacing that does not divide the chunk (the machine's step count carries over) and a
// porosity tolerance no bed meets (the bed's status, porosity_off_target, carries over too).

// (the oscillation scaled to the 6 mm cone, as scenes/liggghts_cycle.toml: periods of 8 ms)
const std::vector<std::string> kCycleSets = {"ip.install=wished_in_place", "cycle.advance_max=0.3",
                                             "cycle.oscillation_velocity=0.05", "cycle.oscillation_left=0.002",
                                             "cycle.oscillation_right=0.004", "cycle.oscillation_back=0.002",
                                             "dem.freeze_distance=0.002", "dem.checkpoint_every=2000",
                                             "dem.record_every=30", "dem.porosity_tolerance=1e-9",
                                             // the peak test to ER_S 0.25: SE then spans several chunks
                                             "dem.peak_expansion=0.25", "dem.peak_steady_rise=0"};

// the summary JSON without its wall times (the only numbers a resumed run may change)
nlohmann::json WithoutWallTimes(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key().find("wall_time") == std::string::npos) out[it.key()] = WithoutWallTimes(it.value());
    return out;
  }
  if (j.is_array())
    for (auto& x : j) x = WithoutWallTimes(x);
  return j;
}

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  return b;
}

// a time-series sample as the bits of its fields
std::vector<std::uint64_t> SampleBits(const CycleSample& s) {
  std::vector<std::uint64_t> b = {std::uint64_t(s.cycle), std::uint64_t(s.stage)};
  for (double v : {s.t, s.ER_S, s.ER_T, s.v_S, s.v_T, s.z_tip, s.z_shaft, s.x_TO, s.F_S_r, s.F_Tcyl_r, s.Q_T, s.Q_S,
                   s.F_x, s.W_tot})
    b.push_back(Bits(v));
  return b;
}

// the same summary (all numbers but wall times), time series and final state, bit for bit
void ExpectSameCycle(const DemRunResult& a, const DemRunResult& b) {
  const nlohmann::json ja = WithoutWallTimes(a.json), jb = WithoutWallTimes(b.json);
  EXPECT_TRUE(ja == jb) << "resumed against uninterrupted: " << nlohmann::json::diff(ja, jb).dump().substr(0, 2000);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k)
    ASSERT_EQ(SampleBits(a.samples[k]), SampleBits(b.samples[k])) << "row " << k;
  EXPECT_EQ(a.cycle_steps, b.cycle_steps);
  EXPECT_EQ(a.shaft_advance, b.shaft_advance);
  EXPECT_EQ(a.probe_dt, b.probe_dt);
  // what the command writes besides the JSON: peak_test.csv, stress_profile.csv, the reports
  EXPECT_EQ(a.peak.ER, b.peak.ER);
  EXPECT_EQ(a.peak.F_S_r, b.peak.F_S_r);
  EXPECT_EQ(a.peak.status, b.peak.status);
  EXPECT_EQ(a.bed_source, b.bed_source);
  EXPECT_EQ(a.bed_message, b.bed_message);
  EXPECT_EQ(a.bed_measured, b.bed_measured);
  auto measured = [](const BedMeasurement& m) {
    std::vector<double> v = {m.surface_height, m.top_height,       m.porosity,          m.porosity_section,
                             m.bulk_density,   m.coordination,     m.coordination_core, m.rattler_fraction,
                             m.mean_overlap_ratio, m.max_overlap_ratio, m.K0, m.K0_wall, m.stress_ratio_min,
                             m.stress_ratio_max};
    v.insert(v.end(), m.zone_porosity.begin(), m.zone_porosity.end());
    for (const auto& l : m.levels)
      v.insert(v.end(), {l.z, l.depth, l.sigma_v_plane, l.sigma_v_weight, l.sigma_v, l.sigma_h, l.sigma_r_wall,
                         l.rho_b_g_depth});
    return v;
  };
  EXPECT_EQ(measured(a.bed_measurement), measured(b.bed_measurement));
  EXPECT_EQ(a.installed_in_place, b.installed_in_place);
  EXPECT_EQ(a.ip_ran, b.ip_ran);
  const DemState &x = a.bed.state, &y = b.bed.state;
  EXPECT_EQ(x.step, y.step);
  EXPECT_EQ(StateHash(x), StateHash(y));  // positions, velocities, spins: every bit
  EXPECT_EQ(x.id, y.id);
  EXPECT_EQ(x.frozen, y.frozen);
}

class DemCycleCheckpointTest : public DemRunTest {
 protected:
  const Scene cycle_scene_ = LoadSceneFromString(kTiny, "tiny", kCycleSets).scene;
  const BedSetup cycle_setup_ = MakeBedSetup(cycle_scene_);
  DemRunnerOptions Options(const std::string& name) const {
    DemRunnerOptions o;
    o.threads = 1;
    o.last_stage = DemStage::kCycle;
    o.cache_file = cache();
    fs::create_directories(dir_ / name);
    o.cycle_checkpoint_file = (dir_ / name / "checkpoint_cycle.bed").string();
    return o;
  }
  // the uninterrupted cycle (after a first run that fills the bed's and the installed probe's
  // caches, so that every run below takes both from there)
  static const DemRunResult& Uninterrupted(const DemCycleCheckpointTest& t) {
    static std::optional<DemRunResult> full;
    if (!full) {
      DemRunnerOptions fill = t.Options("fill");
      fill.last_stage = DemStage::kSe;
      RunDemStages(t.cycle_scene_, t.cycle_setup_, fill);
      full = RunDemStages(t.cycle_scene_, t.cycle_setup_, t.Options("full"));
    }
    return *full;
  }
  // stops at the first chunk that ends in `stage`
  static void StopIn(DemRunnerOptions& o, const std::string& stage, int& chunks) {
    o.progress = [&chunks, stage](const DemProgress& p) {
      chunks += p.kind == DemProgress::Kind::kStatus && p.text.find("cycle: " + stage) != std::string::npos;
    };
    o.stop = [&chunks] { return chunks >= 1; };
  }
};

TEST_F(DemCycleCheckpointTest, StoppedInTaeAndResumedIsTheUninterruptedCycleBitForBit) {
  const DemRunResult& full = Uninterrupted(*this);
  ASSERT_EQ(full.status, RunStatus::PorosityOffTarget) << full.json.dump(1);
  ASSERT_EQ(full.summary.status, RunStatus::Ok) << full.json.dump(1);  // the cycle's own
  ASSERT_EQ(full.summary.stages.size(), 6u);
  EXPECT_GT(std::count(full.bed.state.frozen.begin(), full.bed.state.frozen.end(), 1), 0);  // freezing in play
  EXPECT_FALSE(fs::exists(Options("full").cycle_checkpoint_file));  // removed once the cycle ended

  DemRunnerOptions o = Options("tae");
  int chunks = 0;
  StopIn(o, "TAE", chunks);
  DemRunResult stopped = RunDemStages(cycle_scene_, cycle_setup_, o);
  ASSERT_EQ(stopped.status, RunStatus::Interrupted) << stopped.json.dump(1);
  EXPECT_EQ(stopped.json["message"], "interrupted (SIGINT/SIGTERM) in TAE");
  EXPECT_EQ(stopped.summary.stages.size(), 2u);  // SE and TPO
  EXPECT_EQ(stopped.cycle_checkpoint, o.cycle_checkpoint_file);
  ASSERT_TRUE(fs::exists(o.cycle_checkpoint_file));
  EXPECT_LT(stopped.cycle_steps, full.cycle_steps);

  DemRunnerOptions again = Options("tae");
  again.resume = true;
  std::vector<std::string> notes;
  again.progress = [&](const DemProgress& p) {
    if (p.kind == DemProgress::Kind::kNote) notes.push_back(p.text);
  };
  int ready = 0;
  again.bed_ready = [&](const Bed&) { ++ready; };
  DemRunResult resumed = RunDemStages(cycle_scene_, cycle_setup_, again);
  EXPECT_TRUE(resumed.cycle_resumed);
  EXPECT_EQ(ready, 0);  // the stages before the cycle did not run again
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes[0].find("resuming the cycle from " + o.cycle_checkpoint_file + " (TAE"), std::string::npos)
      << notes[0];
  EXPECT_EQ(resumed.stages_run, full.stages_run);
  EXPECT_TRUE(resumed.bed_measured && resumed.installed_in_place && resumed.peak_ran);
  ExpectSameCycle(full, resumed);
  EXPECT_FALSE(fs::exists(o.cycle_checkpoint_file));
}

// a periodic checkpoint (taken in SE), continued, stopped again in TAE and continued again
TEST_F(DemCycleCheckpointTest, APeriodicCheckpointContinuesOverTwoInterruptions) {
  const DemRunResult& full = Uninterrupted(*this);
  DemRunnerOptions o = Options("periodic");
  const fs::path se = dir_ / "periodic" / "se.bed";
  int chunks = 0;
  o.progress = [&](const DemProgress& p) {
    if (p.kind == DemProgress::Kind::kStatus && p.stage == DemStage::kCycle &&
        p.text.find("peak test") == std::string::npos && chunks++ == 0) {
      ASSERT_NE(p.text.find("cycle: SE"), std::string::npos) << p.text;
      fs::copy_file(o.cycle_checkpoint_file, se);  // the checkpoint of the first chunk
    }
  };
  DemRunResult first = RunDemStages(cycle_scene_, cycle_setup_, o);
  ExpectSameCycle(full, first);  // checkpoints written along the way change nothing
  ASSERT_TRUE(fs::exists(se));
  fs::copy_file(se, o.cycle_checkpoint_file);

  DemRunnerOptions second = Options("periodic");
  second.resume = true;
  int tae = 0;
  StopIn(second, "TAE", tae);
  DemRunResult stopped = RunDemStages(cycle_scene_, cycle_setup_, second);
  ASSERT_EQ(stopped.status, RunStatus::Interrupted) << stopped.json.dump(1);
  DemRunnerOptions third = Options("periodic");
  third.resume = true;
  DemRunResult resumed = RunDemStages(cycle_scene_, cycle_setup_, third);
  ExpectSameCycle(full, resumed);
}

// a stop asked in the constant-velocity peak test ends the run there (it is short and not
// checkpointed: the next run starts it again), reported as interrupted
TEST_F(DemCycleCheckpointTest, StoppedInThePeakTestEndsTheRunInterrupted) {
  Uninterrupted(*this);  // the caches
  DemRunnerOptions o = Options("peak");
  int chunks = 0;
  StopIn(o, "peak test", chunks);
  DemRunResult r = RunDemStages(cycle_scene_, cycle_setup_, o);
  EXPECT_EQ(chunks, 1);
  ASSERT_EQ(r.status, RunStatus::Interrupted) << r.json.dump(1);
  EXPECT_NE(r.json["message"].get<std::string>().find("in the constant-velocity peak test"), std::string::npos);
  EXPECT_EQ(r.peak.status, "interrupted");
  EXPECT_TRUE(r.summary.stages.empty());
  EXPECT_FALSE(fs::exists(o.cycle_checkpoint_file));
}

TEST_F(DemCycleCheckpointTest, RefusesACheckpointOfOtherInputsOrStagesAndACorruptOne) {
  Uninterrupted(*this);  // the caches
  DemRunnerOptions o = Options("refuse");
  int chunks = 0;
  StopIn(o, "SE", chunks);
  ASSERT_EQ(RunDemStages(cycle_scene_, cycle_setup_, o).status, RunStatus::Interrupted);
  const std::string file = o.cycle_checkpoint_file;
  auto message = [&](const Scene& sc, DemStage last) -> std::string {
    DemRunnerOptions r = Options("refuse");
    r.resume = true;
    r.last_stage = last;
    try {
      RunDemStages(sc, MakeBedSetup(sc), r);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  // another cycle key, another bed key, another last stage
  std::vector<std::string> sets = kCycleSets;
  sets.push_back("cycle.tip_velocity=0.03");
  std::string why = message(LoadSceneFromString(kTiny, "tiny", sets).scene, DemStage::kCycle);
  EXPECT_NE(why.find("cannot continue the cycle from " + file), std::string::npos) << why;
  EXPECT_NE(why.find("made from different inputs: cycle.tip_velocity="), std::string::npos) << why;
  EXPECT_NE(why.find("instead of cycle.tip_velocity=0.03"), std::string::npos) << why;
  sets = kCycleSets;
  sets.push_back("soil.friction=0.5");
  why = message(LoadSceneFromString(kTiny, "tiny", sets).scene, DemStage::kCycle);
  EXPECT_NE(why.find("instead of soil.friction=0.5"), std::string::npos) << why;
  why = message(cycle_scene_, DemStage::kSe);
  EXPECT_NE(why.find("made by a run to the stage cycle, this run's last stage is se"), std::string::npos) << why;
  // one flipped bit
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes[bytes.size() / 2] ^= 0x08;
  std::ofstream(file, std::ios::binary) << bytes;
  why = message(cycle_scene_, DemStage::kCycle);
  EXPECT_NE(why.find("checksum mismatch"), std::string::npos) << why;
  EXPECT_TRUE(fs::exists(file));  // a refused checkpoint stays
}

TEST_F(DemRunTest, StageNames) {
  for (DemStage s : {DemStage::kBed, DemStage::kIp, DemStage::kSe, DemStage::kCycle})
    EXPECT_EQ(ParseDemStage(DemStageName(s)), s);
  EXPECT_THROW(ParseDemStage("tpo"), InputError);
}

}  // namespace
}  // namespace burrow::dem
