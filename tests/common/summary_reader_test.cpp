// Regression tests for the summary reader (src/common/cycle.h SummaryFromJson,
// SummariesFromJsonText), from fuzzing it (fuzz/fuzz_summary.cpp, docs/hardening.md). The contract:
// any text gives summaries or an InputError that names the file and the key; nothing else escapes
// (`burrow dataset` and `burrow scale` turned other exceptions into "unexpected error", exit 4).
#include "common/cycle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace burrow {
namespace {

using ::testing::HasSubstr;

// the smallest summary the reader accepts (one SE stage)
nlohmann::json Minimal() {
  return nlohmann::json::parse(R"({"engine":"rom","status":"ok","gravity":{"N":1},"F_S_r_target":1,
    "F_Tcyl_r_target":1,"stages":[{"name":"SE","cycle":1,"end":"C1","t_start":0,"t_end":1,"ER_S_end":0,
    "ER_T_end":0,"tip_advance":0,"work":0}],"advance_per_cycle":0,
    "work":{"W_SE":0,"W_TP":0,"W_TO":0,"W_TAE":0,"W_SC":0,"W_SR":0,"W_TAC":0}})");
}

std::string InputErrorOf(const std::string& text) {
  try {
    SummariesFromJsonText(text, "summary s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for " << text;
  return "";
}

TEST(SummaryReader, ReadsASummaryAndPaperLevels) {
  std::vector<std::string> labels;
  auto one = SummariesFromJsonText(Minimal().dump(), "summary s.json", &labels);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(labels, std::vector<std::string>{""});
  EXPECT_EQ(one[0].stages.size(), 1u);
  nlohmann::json paper = {{"levels", {Minimal(), Minimal()}}};
  auto two = SummariesFromJsonText(paper.dump(), "summary p.json", &labels);
  EXPECT_EQ(two.size(), 2u);
  EXPECT_EQ(labels, (std::vector<std::string>{"levels[0]", "levels[1]"}));
  // what ToJson writes reads back to the same JSON
  EXPECT_EQ(ToJson(SummaryFromJson(ToJson(one[0]), "again")), ToJson(one[0]));
}

// fuzz finding: a number beyond the range of a double is a JSON out_of_range exception in
// nlohmann::json, not a parse_error; the readers only caught parse_error
TEST(SummaryReader, NumberBeyondDoubleRangeIsAnInputError) {
  nlohmann::json j = Minimal();
  std::string text = j.dump();
  text.replace(text.find("\"F_S_r_target\":1"), 16, "\"F_S_r_target\":354.3E06588552107");
  EXPECT_THAT(InputErrorOf(text), HasSubstr("summary s.json: not valid JSON"));
  EXPECT_THROW(SummaryJsonFromText("[1e400]", "summary x.json"), InputError);
  EXPECT_THROW(SummaryJsonFromText("{\"a\":", "summary x.json"), InputError);
}

// found reviewing the fuzz target: "levels" that is not an array made operator[] throw
// nlohmann's type_error (the fuzzer did not reach it in 5 minutes; seeds now include a levels file)
TEST(SummaryReader, LevelsThatAreNotAnArrayAreAnInputError) {
  for (const char* text : {R"({"levels":5})", R"({"levels":{"a":1}})", R"({"levels":"x"})", R"({"levels":null})"})
    EXPECT_THAT(InputErrorOf(text), HasSubstr("levels must be an array")) << text;
  EXPECT_THAT(InputErrorOf(R"({"levels":[5]})"), HasSubstr("summary s.json levels[0]: a summary must be a JSON object"));
}

// fuzz finding (UBSan float-cast-overflow): "cycle": 1e300 was cast to int, undefined behaviour
TEST(SummaryReader, CountsOutOfIntRangeAreAnInputError) {
  nlohmann::json j = Minimal();
  j["stages"][0]["cycle"] = 1e300;
  EXPECT_THAT(InputErrorOf(j.dump()), HasSubstr("stages[0]: key cycle = 1e+300: must be a whole number"));
  j["stages"][0]["cycle"] = 0;
  EXPECT_THAT(InputErrorOf(j.dump()), HasSubstr("key cycle = 0: must be a whole number in [1,"));
  j["stages"][0]["cycle"] = 2.5;
  EXPECT_THAT(InputErrorOf(j.dump()), HasSubstr("key cycle = 2.5"));
  j["stages"][0]["cycle"] = 2;
  j["cycles_completed"] = -1e19;
  EXPECT_THAT(InputErrorOf(j.dump()), HasSubstr("key cycles_completed = -1e+19: must be a whole number in [0,"));
  j["cycles_completed"] = 3;
  auto s = SummariesFromJsonText(j.dump(), "summary s.json");
  EXPECT_EQ(s[0].stages[0].cycle, 2);
  EXPECT_EQ(s[0].cycles_completed, 3);
}

}  // namespace
}  // namespace burrow
