// LoadParameterFile: the parameters `validate --params` reads, from best.json or an RTAB-Map ini.
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ga/run_files.h"
#include "tests/support/test_files.h"

namespace evoloop::ga {
namespace {

using evoloop::testing::TempDir;

using Parameters = std::vector<std::pair<std::string, std::string>>;

constexpr char kDefaultCurveText[] =
    "0.1 0.36 0.30 0.16 0.062 0.0151 0.00255 0.000324 2.5e-05 1.3e-06 4.8e-08 1.2e-09 1.9e-11 "
    "2.2e-13 1.7e-15 8.5e-18 2.9e-20 6.9e-23";

std::string Write(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadParameterFile(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

BestResult Evolved() {
  BestResult b;
  b.prediction_lc = {0.1,  0.8,   0.4,   0.2,   0.05, 0.01, 0.001, 1e-4, 1e-5,
                     1e-6, 1e-07, 1e-08, 1e-09, 0,    0,    0,     0,    1.0 / 3.0};
  b.parameters = {{"Rtabmap/LoopThr", "0.075"}, {"Vis/MinInliers", "14"}};
  b.fitness = 31;
  b.fitness_kind = "loop_closures";
  b.generation = 9;
  b.loop_closures = 31;
  return b;
}

TEST(LoadParameterFile, ReadsBestJson) {
  TempDir dir("ga_params");
  const BestResult b = Evolved();
  EXPECT_TRUE(LoadParameterFile(Write(dir, "best.json", BestJson(b))) == b);
}

TEST(LoadParameterFile, ReadsTheIniWeWrite) {
  TempDir dir("ga_params");
  const BestResult b = Evolved();
  const BestResult read = LoadParameterFile(Write(dir, "best_rtabmap.ini", BestRtabmapIni(b, "x")));
  EXPECT_EQ(read.prediction_lc, b.prediction_lc);
  EXPECT_EQ(read.parameters, b.parameters);
}

// RTAB-Map's own config: QSettings' backslashes, Version, other sections with GUI settings.
TEST(LoadParameterFile, ReadsAnRtabmapConfig) {
  TempDir dir("ga_params");
  const std::string path =
      Write(dir, "rtabmap.ini",
            std::string("; written by RTAB-Map\n[Camera]\nimgRate=15\n\n[Core]\nVersion=0.21.0\n"
                        "Bayes\\PredictionLC=\"") +
                kDefaultCurveText +
                "\"\r\n  Mem\\STMSize = 12 \n# a comment\nRtabmap\\LoopThr=0.11\n"
                "[Gui]\nGeneral\\theme=dark\n");
  const BestResult b = LoadParameterFile(path);
  EXPECT_EQ(b.prediction_lc[0], 0.1);
  EXPECT_EQ(b.prediction_lc[17], 6.9e-23);
  const Parameters expected = {{"Mem/STMSize", "12"}, {"Rtabmap/LoopThr", "0.11"}};
  EXPECT_EQ(b.parameters, expected);
}

TEST(LoadParameterFile, ReadsPlainKeyValueLines) {
  TempDir dir("ga_params");
  const BestResult b = LoadParameterFile(
      Write(dir, "params.txt", std::string("Bayes/PredictionLC=") + kDefaultCurveText + "\n"));
  EXPECT_EQ(b.prediction_lc[1], 0.36);
  EXPECT_TRUE(b.parameters.empty());
}

TEST(LoadParameterFile, MissingFileNamesIt) {
  TempDir dir("ga_params");
  const std::string path = (dir / "nope.ini").string();
  EXPECT_EQ(ErrorOf(path), path + ": cannot read: No such file or directory");
}

TEST(LoadParameterFile, SeventeenValuesNameTheFileAndLine) {
  TempDir dir("ga_params");
  const std::string curve(kDefaultCurveText);
  const std::string path =
      Write(dir, "short.ini", "[Core]\nBayes/PredictionLC=" + curve.substr(0, curve.rfind(' ')));
  EXPECT_EQ(ErrorOf(path), path + ": line 2: Bayes/PredictionLC: 17 values, expected 18");
}

TEST(LoadParameterFile, NonNumberNamesTheFileAndLine) {
  TempDir dir("ga_params");
  const std::string path =
      Write(dir, "bad.ini",
            "# x\n[Core]\nBayes/PredictionLC=0.1 0.36 abc 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n");
  EXPECT_EQ(ErrorOf(path), path + ": line 3: Bayes/PredictionLC: \"abc\" is not a number");
}

TEST(LoadParameterFile, OtherIniErrorsAreOneLine) {
  TempDir dir("ga_params");
  std::string path = Write(dir, "nocurve.ini", "[Core]\nMem/STMSize=10\n");
  EXPECT_EQ(ErrorOf(path), path + ": no Bayes/PredictionLC in [Core]");
  path = Write(dir, "noeq.ini", "[Core]\nMem/STMSize\n");
  EXPECT_EQ(ErrorOf(path), path + ": line 2: expected Key=value, got \"Mem/STMSize\"");
  path = Write(dir, "twice.ini", "Mem/STMSize=10\nMem\\STMSize=11\n");
  EXPECT_EQ(ErrorOf(path), path + ": line 2: Mem/STMSize given twice");
  path = Write(dir, "range.ini", "Bayes/PredictionLC=0.1 2 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n");
  EXPECT_EQ(ErrorOf(path),
            path + ": line 1: Bayes/PredictionLC LC = 2: expected a value in [0, 1]");
}

TEST(LoadParameterFile, BadJsonNamesTheFile) {
  TempDir dir("ga_params");
  const std::string path = Write(dir, "best.json", "{\"prediction_lc\": [1, 2]}");
  const std::string message = ErrorOf(path);
  EXPECT_EQ(message.find(path + ": \"prediction_lc\": expected an array of 18 numbers"), 0u)
      << message;
}

}  // namespace
}  // namespace evoloop::ga
