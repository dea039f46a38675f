// The DEM's stage runner (dem_reference/dem_run.h) on a tiny scene (~240 grains, a 6 mm probe):
// it never prints, reports progress through its callback, stops with status "interrupted" when the
// stop callback asks (in the bed's settling after a checkpoint, in the IP with the bed from the
// cache), and returns the summary JSON with the ROM's summary type.
#include "dem_reference/dem_run.h"

#include <gtest/gtest.h>

#include <filesystem>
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

TEST_F(DemRunTest, StageNames) {
  for (DemStage s : {DemStage::kBed, DemStage::kIp, DemStage::kSe, DemStage::kCycle})
    EXPECT_EQ(ParseDemStage(DemStageName(s)), s);
  EXPECT_THROW(ParseDemStage("tpo"), InputError);
}

}  // namespace
}  // namespace burrow::dem
