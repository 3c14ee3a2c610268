#include "ga/run_files.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_files.h"

namespace evoloop::ga {
namespace {

using evoloop::testing::TempDir;

// RTAB-Map's default Bayes/PredictionLC.
constexpr std::array<double, 18> kDefaultCurve = {
    0.1,     0.36,    0.30,    0.16,    0.062,   0.0151,  0.00255, 0.000324, 2.5e-05,
    1.3e-06, 4.8e-08, 1.2e-09, 1.9e-11, 2.2e-13, 1.7e-15, 8.5e-18, 2.9e-20,  6.9e-23};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

EvaluationRecord Record(int index) {
  EvaluationRecord r;
  r.run_id = "run-20240101";
  r.evaluation_id = "g2-i" + std::to_string(index);
  r.generation = 2;
  r.index = index;
  r.attempt = 1 + index % 2;
  r.genome = "0110100" + std::to_string(index % 2);
  r.prediction_lc = kDefaultCurve;
  r.prediction_lc[1] = 0.1 * (index + 1) + 1.0 / 3.0;  // needs all 17 digits to round trip
  r.parameters = {{"Rtabmap/LoopThr", "0.11"}, {"Mem/STMSize", std::to_string(10 + index)}};
  r.fitness_kind = "precision_aware";
  r.fitness = 23.5 - index;
  r.loop_closures = 27 + index;
  r.has_ground_truth = index != 1;
  r.true_positives = 25;
  r.false_positives = 2 + index;
  r.frames_processed = 4000000000u;  // above INT32_MAX
  r.robot_id = "robot-" + std::to_string(index);
  r.episode_duration_s = 120.25;
  r.wall_duration_s = 131.0 / 7.0;
  return r;
}

void ExpectSameRecord(const EvaluationRecord& a, const EvaluationRecord& b) {
  EXPECT_EQ(a.run_id, b.run_id);
  EXPECT_EQ(a.evaluation_id, b.evaluation_id);
  EXPECT_EQ(a.generation, b.generation);
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.attempt, b.attempt);
  EXPECT_EQ(a.genome, b.genome);
  EXPECT_EQ(a.prediction_lc, b.prediction_lc);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.fitness_kind, b.fitness_kind);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.loop_closures, b.loop_closures);
  EXPECT_EQ(a.has_ground_truth, b.has_ground_truth);
  EXPECT_EQ(a.true_positives, b.true_positives);
  EXPECT_EQ(a.false_positives, b.false_positives);
  EXPECT_EQ(a.frames_processed, b.frames_processed);
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.episode_duration_s, b.episode_duration_s);
  EXPECT_EQ(a.wall_duration_s, b.wall_duration_s);
  EXPECT_TRUE(a == b);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// ---- EvaluationRecord JSON ------------------------------------------------------------------

TEST(EvaluationRecordJson, RoundTripsEveryField) {
  const EvaluationRecord r = Record(2);
  const nlohmann::ordered_json json = ToJson(r);
  ExpectSameRecord(EvaluationRecordFromJson(json), r);
  ExpectSameRecord(EvaluationRecordFromJson(nlohmann::ordered_json::parse(json.dump())), r);
}

TEST(EvaluationRecordJson, KeysFollowTheStructAndParametersKeepTheirOrder) {
  const std::string line = ToJson(Record(0)).dump();
  EXPECT_EQ(line.find("{\"run_id\":\"run-20240101\",\"evaluation_id\":\"g2-i0\",\"generation\":2,"),
            0u)
      << line;
  EXPECT_NE(line.find("\"parameters\":{\"Rtabmap/LoopThr\":\"0.11\",\"Mem/STMSize\":\"10\"}"),
            std::string::npos)
      << line;
}

TEST(EvaluationRecordJson, NonFiniteNumbersAreNullAndReadBackAsNaN) {
  EvaluationRecord r = Record(0);
  r.fitness = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::ordered_json json = ToJson(r);
  EXPECT_TRUE(json.at("fitness").is_null());
  EXPECT_TRUE(std::isnan(EvaluationRecordFromJson(json).fitness));
}

TEST(EvaluationRecordJson, MissingOrMistypedKeysThrowNamingTheKey) {
  nlohmann::ordered_json json = ToJson(Record(0));
  json.erase("robot_id");
  EXPECT_EQ(ErrorOf([&] { EvaluationRecordFromJson(json); }), "\"robot_id\": missing");

  json = ToJson(Record(0));
  json["loop_closures"] = "many";
  EXPECT_EQ(ErrorOf([&] { EvaluationRecordFromJson(json); }),
            "\"loop_closures\": expected an integer, got \"many\"");

  json = ToJson(Record(0));
  json["true_positives"] = -1;
  EXPECT_EQ(ErrorOf([&] { EvaluationRecordFromJson(json); }),
            "\"true_positives\": out of range: -1");

  json = ToJson(Record(0));
  json["prediction_lc"].erase(0);
  EXPECT_NE(ErrorOf([&] {
              EvaluationRecordFromJson(json);
            }).find("\"prediction_lc\": expected an array of 18 numbers"),
            std::string::npos);

  json = ToJson(Record(0));
  json["genome"] = "01x";
  EXPECT_EQ(ErrorOf([&] { EvaluationRecordFromJson(json); }), "\"genome\": expected only 0 and 1");

  EXPECT_THROW(EvaluationRecordFromJson(nlohmann::ordered_json::array()), std::invalid_argument);
}

// ---- EvaluationLog --------------------------------------------------------------------------

TEST(EvaluationLog, AppendsLinesThatReadBackEqual) {
  TempDir dir("ga_log");
  const std::string path = (dir / "evaluations.jsonl").string();
  EvaluationLog log(path);
  for (int i = 0; i < 3; ++i) log.Append(Record(i));
  EXPECT_TRUE(log.warnings().empty());

  const std::string text = ReadText(path);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  std::vector<std::string> warnings;
  const std::vector<EvaluationRecord> records = EvaluationLog::Read(path, &warnings);
  ASSERT_EQ(records.size(), 3u);
  for (int i = 0; i < 3; ++i) ExpectSameRecord(records[i], Record(i));
  EXPECT_TRUE(warnings.empty());
}

TEST(EvaluationLog, MissingFileReadsAsEmpty) {
  TempDir dir("ga_log");
  EXPECT_TRUE(EvaluationLog::Read((dir / "none.jsonl").string()).empty());
}

TEST(EvaluationLog, TornLastLineIsSkippedAndReported) {
  TempDir dir("ga_log");
  const std::string path = (dir / "evaluations.jsonl").string();
  const std::string line2 = ToJson(Record(2)).dump();
  WriteText(path, ToJson(Record(0)).dump() + "\n" + ToJson(Record(1)).dump() + "\n" +
                      line2.substr(0, line2.size() / 2));

  std::vector<std::string> warnings;
  const std::vector<EvaluationRecord> records = EvaluationLog::Read(path, &warnings);
  ASSERT_EQ(records.size(), 2u);
  ExpectSameRecord(records[1], Record(1));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].find(path + ":3: torn last line"), 0u) << warnings[0];
  EXPECT_EQ(EvaluationLog::Read(path).size(), 2u);  // without a warning list too
}

// A resumed run appends after the torn line: it must not glue the new record onto it.
TEST(EvaluationLog, OpeningDropsATornLastLineBeforeAppending) {
  TempDir dir("ga_log");
  const std::string path = (dir / "evaluations.jsonl").string();
  const std::string line1 = ToJson(Record(1)).dump();
  WriteText(path, ToJson(Record(0)).dump() + "\n" + line1.substr(0, 40));

  EvaluationLog log(path);
  ASSERT_EQ(log.warnings().size(), 1u);
  EXPECT_NE(log.warnings()[0].find("torn last line (40 bytes, not valid JSON) dropped"),
            std::string::npos)
      << log.warnings()[0];
  log.Append(Record(1));

  std::vector<std::string> warnings;
  const std::vector<EvaluationRecord> records = EvaluationLog::Read(path, &warnings);
  ASSERT_EQ(records.size(), 2u);
  ExpectSameRecord(records[1], Record(1));
  EXPECT_TRUE(warnings.empty());
}

TEST(EvaluationLog, OpeningKeepsAWholeLastRecordWithoutItsNewline) {
  TempDir dir("ga_log");
  const std::string path = (dir / "evaluations.jsonl").string();
  WriteText(path, ToJson(Record(0)).dump());
  EvaluationLog log(path);
  EXPECT_TRUE(log.warnings().empty());
  log.Append(Record(1));
  ASSERT_EQ(EvaluationLog::Read(path).size(), 2u);
}

TEST(EvaluationLog, BadMiddleLineThrowsWithItsLineNumber) {
  TempDir dir("ga_log");
  const std::string path = (dir / "evaluations.jsonl").string();
  WriteText(path, ToJson(Record(0)).dump() + "\n{\"run_id\": \n" + ToJson(Record(2)).dump() + "\n");
  const std::string message = ErrorOf([&] { EvaluationLog::Read(path); });
  EXPECT_EQ(message.find(path + ":2: not valid JSON"), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// A last line that is JSON but not a record is no torn write: it is an error.
TEST(EvaluationLog, WrongRecordOnTheLastLineThrows) {
  TempDir dir("ga_log");
  const std::string path = (dir / "evaluations.jsonl").string();
  nlohmann::ordered_json json = ToJson(Record(1));
  json.erase("fitness");
  WriteText(path, ToJson(Record(0)).dump() + "\n" + json.dump() + "\n");
  EXPECT_EQ(ErrorOf([&] { EvaluationLog::Read(path); }), path + ":2: \"fitness\": missing");
}

TEST(EvaluationLog, AppendToAMissingFolderThrows) {
  TempDir dir("ga_log");
  EvaluationLog log((dir / "missing" / "evaluations.jsonl").string());
  EXPECT_THROW(log.Append(Record(0)), std::runtime_error);
}

// ---- generations.csv ------------------------------------------------------------------------

TEST(GenerationsCsv, HeaderAndRowsExactly) {
  GenerationRow row;
  row.generation = 3;
  row.best = 27;
  row.mean = 76.0 / 3.0;
  row.worst = 12;
  row.best_so_far = 28;
  row.evaluations = 40;
  row.elapsed_s = 3601.5;
  row.mean_true_positives = 24.125;
  row.mean_false_positives = 1e-12;
  GenerationRow nan_row;
  nan_row.mean_true_positives = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(GenerationsCsv({row, nan_row}),
            "generation,best,mean,worst,best_so_far,evaluations,elapsed_s,mean_true_positives,"
            "mean_false_positives\n"
            "3,27,25.33333333,12,28,40,3601.5,24.125,1e-12\n"
            "0,0,0,0,0,0,0,nan,0\n");
}

TEST(GenerationsCsv, EmptyHasTheHeaderOnly) {
  EXPECT_EQ(GenerationsCsv({}),
            "generation,best,mean,worst,best_so_far,evaluations,elapsed_s,mean_true_positives,"
            "mean_false_positives\n");
}

// ---- best.json ------------------------------------------------------------------------------

BestResult Best() {
  BestResult b;
  b.prediction_lc = kDefaultCurve;
  b.prediction_lc[2] = 0.1 + 0.2;  // 0.30000000000000004
  b.parameters = {{"Rtabmap/LoopThr", "0.11"}, {"Mem/STMSize", "10"}};
  b.fitness = 27;
  b.fitness_kind = "loop_closures";
  b.generation = 12;
  b.index = 3;
  b.genome = "0110";
  b.loop_closures = 27;
  b.true_positives = 25;
  b.false_positives = 2;
  b.has_ground_truth = true;
  return b;
}

TEST(BestJson, RoundTrips) {
  const BestResult b = Best();
  const std::string text = BestJson(b);
  EXPECT_TRUE(BestFromJson(text) == b) << text;
  const nlohmann::ordered_json json = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(json.at("prediction_lc").size(), 18u);
  EXPECT_EQ(json.at("prediction_lc_string"),
            "0.1 0.36 0.30000000000000004 0.16 0.062 0.0151 0.00255 0.000324 2.5e-05 1.3e-06 "
            "4.8e-08 1.2e-09 1.9e-11 2.2e-13 1.7e-15 8.5e-18 2.9e-20 6.9e-23");
  EXPECT_EQ(json.at("fitness"), 27.0);
  EXPECT_EQ(json.at("fitness_kind"), "loop_closures");
  EXPECT_EQ(json.at("parameters").dump(), "{\"Rtabmap/LoopThr\":\"0.11\",\"Mem/STMSize\":\"10\"}");
  EXPECT_EQ(json.begin().key(), "prediction_lc");
}

TEST(BestJson, AHandWrittenFileNeedsOnlyTheCurve) {
  const BestResult b = BestFromJson(
      "{\"prediction_lc\": [0.1, 0.5, 0.2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],"
      " \"parameters\": {\"Mem/STMSize\": 12, \"Kp/TfIdfLikelihoodUsed\": true}}");
  EXPECT_EQ(b.prediction_lc[1], 0.5);
  EXPECT_EQ(b.fitness, 0);
  const std::vector<std::pair<std::string, std::string>> parameters = {
      {"Mem/STMSize", "12"}, {"Kp/TfIdfLikelihoodUsed", "true"}};
  EXPECT_EQ(b.parameters, parameters);
}

TEST(BestJson, BadFilesThrowOneLine) {
  const std::string zeros16 = "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0";
  const std::string spaced16 = " 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0";
  EXPECT_EQ(ErrorOf([] { BestFromJson("{}"); }), "\"prediction_lc\": missing");
  EXPECT_EQ(ErrorOf([&] { BestFromJson("{\"prediction_lc\": [0.1, 1.5, " + zeros16 + "]}"); }),
            "Bayes/PredictionLC LC = 1.5: expected a value in [0, 1]");
  EXPECT_EQ(ErrorOf([&] {
              BestFromJson("{\"prediction_lc\": [0.1, 0.5, " + zeros16 +
                           "], \"prediction_lc_string\": \"0.1 0.4" + spaced16 + "\"}");
            }),
            "\"prediction_lc_string\": disagrees with \"prediction_lc\"");
  EXPECT_EQ(ErrorOf([&] {
              BestFromJson("{\"prediction_lc\": [0.1, 0.5, " + zeros16 + "], \"generation\": 1.5}");
            }),
            "\"generation\": expected an integer, got 1.5");
  const std::string parse_error = ErrorOf([] { BestFromJson("{\"prediction_lc\": [0.1,"); });
  EXPECT_EQ(parse_error.find("not valid JSON"), 0u) << parse_error;
  EXPECT_EQ(parse_error.find('\n'), std::string::npos) << parse_error;
}

// ---- best_rtabmap.ini -----------------------------------------------------------------------

TEST(BestRtabmapIni, ExactText) {
  EXPECT_EQ(BestRtabmapIni(Best(), "evoloop GA run run-20240101\nconfig ga.yaml"),
            "# evoloop GA run run-20240101\n"
            "# config ga.yaml\n"
            "# Fitness 27 (loop_closures) at generation 12, individual 3: 27 loop closures, 25 "
            "true positives, 2 false positives\n"
            "# Genome 0110\n"
            "[Core]\n"
            "Bayes/PredictionLC=0.1 0.36 0.30000000000000004 0.16 0.062 0.0151 0.00255 0.000324 "
            "2.5e-05 1.3e-06 4.8e-08 1.2e-09 1.9e-11 2.2e-13 1.7e-15 8.5e-18 2.9e-20 6.9e-23\n"
            "Rtabmap/LoopThr=0.11\n"
            "Mem/STMSize=10\n");
}

TEST(BestRtabmapIni, CurveLineParsesBackToTheSameDoubles) {
  BestResult b = Best();
  for (size_t i = 0; i < b.prediction_lc.size(); ++i) b.prediction_lc[i] = 1.0 / (3.0 + i);
  b.has_ground_truth = false;
  const std::string ini = BestRtabmapIni(b, "");
  EXPECT_EQ(ini.find("# Fitness 27 (loop_closures) at generation 12, individual 3: 27 loop "
                     "closures\n"),
            0u)
      << ini;
  const std::string key = "\nBayes/PredictionLC=";
  const size_t begin = ini.find(key) + key.size();
  std::istringstream values(ini.substr(begin, ini.find('\n', begin) - begin));
  std::vector<double> parsed;
  for (std::string token; values >> token;) {
    double v = 0;
    std::from_chars(token.data(), token.data() + token.size(), v);
    parsed.push_back(v);
  }
  ASSERT_EQ(parsed.size(), 18u);
  for (size_t i = 0; i < 18; ++i) EXPECT_EQ(parsed[i], b.prediction_lc[i]) << i;
}

TEST(BestRtabmapIni, ValuesOutsideTheUnitIntervalThrow) {
  BestResult b = Best();
  b.prediction_lc[5] = 1.0000001;
  EXPECT_EQ(ErrorOf([&] { BestRtabmapIni(b, ""); }),
            "Bayes/PredictionLC N4 = 1.0000001: expected a value in [0, 1]");
  b.prediction_lc[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(BestRtabmapIni(b, ""), std::invalid_argument);
  b.prediction_lc[5] = -0.01;
  EXPECT_THROW(BestRtabmapIni(b, ""), std::invalid_argument);
}

TEST(BestRtabmapIni, ParametersThatBreakTheFormatThrow) {
  BestResult b = Best();
  b.parameters = {{"Mem/STMSize", "1\n[Other]"}};
  EXPECT_THROW(BestRtabmapIni(b, ""), std::invalid_argument);
  b.parameters = {{"A=B", "1"}};
  EXPECT_THROW(BestRtabmapIni(b, ""), std::invalid_argument);
  b.parameters = {{"Mem/STMSize", "1"}, {"Mem/STMSize", "2"}};
  EXPECT_THROW(BestRtabmapIni(b, ""), std::invalid_argument);
  b.parameters = {{"Bayes/PredictionLC", "0.1"}};
  EXPECT_THROW(BestRtabmapIni(b, ""), std::invalid_argument);
}

}  // namespace
}  // namespace evoloop::ga
