#include "ga/genome.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ga/config.h"
#include "params/parameters.h"

namespace evoloop::ga {
namespace {

constexpr double kTol = 1e-12;

// A genome of the paper's layout from one 16-bit code per variable, written MSB first by hand
// (independent of Encode).
Genome FromCodes(const std::vector<uint32_t>& codes) {
  Genome genome;
  for (uint32_t code : codes) {
    for (int b = 15; b >= 0; --b) genome.push_back((code >> b) & 1);
  }
  return genome;
}

TEST(GaLayout, PaperHas17VariablesOf16BitsInTable2Order) {
  const ChromosomeLayout layout = ChromosomeLayout::Paper();
  ASSERT_EQ(layout.bits(), 272u);
  ASSERT_EQ(layout.genes().size(), 17u);
  EXPECT_EQ(layout.genes()[0].name, "LC");
  EXPECT_EQ(layout.genes()[0].min, 0.3);
  EXPECT_EQ(layout.genes()[0].max, 1.0);
  const double kMax[16] = {0.3,      0.3,      0.1,       0.1,      0.05,    0.05,
                           0.005,    0.005,    0.0005,    0.0005,   0.00005, 0.00005,
                           0.000005, 0.000005, 0.0000005, 0.0000005};
  for (int k = 1; k <= 16; ++k) {
    const GeneRange& gene = layout.genes()[static_cast<size_t>(k)];
    EXPECT_EQ(gene.name, "D" + std::to_string(k));
    EXPECT_EQ(gene.min, 0.0);
    EXPECT_EQ(gene.max, kMax[k - 1]) << gene.name;
    EXPECT_EQ(gene.bits, 16);
    EXPECT_FALSE(gene.integer);
    EXPECT_EQ(layout.offset(static_cast<size_t>(k)), static_cast<size_t>(16 * k));
  }
}

TEST(GaLayout, ExtendedAppendsTheDefaultGenes) {
  GaConfig config = DefaultConfig();
  EXPECT_EQ(ChromosomeLayout::FromConfig(config).bits(), 272u);
  config.extended = true;
  const ChromosomeLayout layout = ChromosomeLayout::FromConfig(config);
  ASSERT_EQ(layout.genes().size(), 22u);
  EXPECT_EQ(layout.bits(), 352u);
  EXPECT_EQ(layout.genes()[17].name, "Rtabmap/LoopThr");
  EXPECT_EQ(layout.genes()[18].name, "Mem/STMSize");
  EXPECT_TRUE(layout.genes()[18].integer);
  EXPECT_EQ(layout.genes()[21].name, "Kp/MaxFeatures");
  EXPECT_EQ(layout.offset(21), 336u);
}

TEST(GaLayout, RejectsInvalidOrDuplicateGenes) {
  EXPECT_THROW(ChromosomeLayout::Extended({{"A", 1, 1, false, 16}}), std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"A", 0, 1, false, 0}}), std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"A", 0, 1, false, 33}}), std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"", 0, 1, false, 16}}), std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"A", 0, 1, false, 8}, {"A", 0, 2, false, 8}}),
               std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"LC", 0, 1, false, 8}}), std::invalid_argument);
  EXPECT_NO_THROW(ChromosomeLayout::Extended(
      {{"Rtabmap/LoopThr", 0, 1, false, 32}, {"Evoloop/IcpVerification", 0, 1, true, 1}}));
  // Parameter genes must be parameters of the vocabulary, within their own ranges.
  EXPECT_THROW(ChromosomeLayout::Extended({{"A", 0, 1, false, 32}}), std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"Mem/STMSize", -1, 5, true, 4}}),
               std::invalid_argument);
  EXPECT_THROW(ChromosomeLayout::Extended({{"Evoloop/IcpVerification", 0, 1, true, 2}}),
               std::invalid_argument);
}

TEST(GaDecode, AllZeroGivesFlatCurveAtLcMinimum) {
  const Decoded d = Decode(ChromosomeLayout::Paper(), Genome(272, 0));
  EXPECT_EQ(d.prediction_lc[0], 0.1);
  for (size_t i = 1; i < 18; ++i) EXPECT_EQ(d.prediction_lc[i], 0.3) << i;
  ASSERT_EQ(d.variables.size(), 17u);
  EXPECT_EQ(d.variables[0], 0.3);
  for (size_t i = 1; i < 17; ++i) EXPECT_EQ(d.variables[i], 0.0);
  EXPECT_TRUE(d.parameters.empty());
}

TEST(GaDecode, AllOneGivesEveryMaximumAndTheCumulativeCurve) {
  const Decoded d = Decode(ChromosomeLayout::Paper(), Genome(272, 1));
  EXPECT_EQ(d.variables[0], 1.0);
  EXPECT_EQ(d.variables[1], 0.3);
  EXPECT_EQ(d.variables[16], 0.0000005);
  // LC = 1, then N1 = 1 - 0.3, N2 = 0.7 - 0.3, N3 = 0.4 - 0.1, ... each pair's D a tenth of
  // the previous pair's, except 0.1 -> 0.05.
  const double expected[18] = {0.1,     1.0,    0.7,      0.4,     0.3,       0.2,
                               0.15,    0.1,    0.095,    0.09,    0.0895,    0.089,
                               0.08895, 0.0889, 0.088895, 0.08889, 0.0888895, 0.088889};
  for (size_t i = 0; i < 18; ++i) EXPECT_NEAR(d.prediction_lc[i], expected[i], kTol) << i;
}

TEST(GaDecode, BitsAreReadMostSignificantFirst) {
  const ChromosomeLayout layout = ChromosomeLayout::Paper();
  Genome genome(272, 0);
  genome[0] = 1;  // the top bit of LC: u = 32768
  EXPECT_NEAR(Decode(layout, genome).variables[0], 0.3 + 0.7 * 32768.0 / 65535.0, kTol);
  genome[0] = 0;
  genome[15] = 1;  // the bottom bit of LC: u = 1
  EXPECT_NEAR(Decode(layout, genome).variables[0], 0.3 + 0.7 / 65535.0, kTol);
  genome[15] = 0;
  genome[16] = 1;  // the top bit of D1
  const Decoded d = Decode(layout, genome);
  EXPECT_EQ(d.variables[0], 0.3);
  EXPECT_NEAR(d.variables[1], 0.3 * 32768.0 / 65535.0, kTol);
}

TEST(GaDecode, LinearInTheCode) {
  // u = 0x9234 = 37428 for LC, 0xFFFF for D1, 0x8001 for D3; the rest 0.
  std::vector<uint32_t> codes(17, 0);
  codes[0] = 0x9234;
  codes[1] = 0xFFFF;
  codes[3] = 0x8001;
  const Decoded d = Decode(ChromosomeLayout::Paper(), FromCodes(codes));
  const double lc = 0.3 + 0.7 * 37428.0 / 65535.0;
  const double d3 = 0.1 * 32769.0 / 65535.0;
  EXPECT_NEAR(d.variables[0], lc, kTol);
  EXPECT_NEAR(d.variables[1], 0.3, kTol);
  EXPECT_NEAR(d.variables[3], d3, kTol);
  EXPECT_NEAR(d.prediction_lc[2], lc - 0.3, kTol);
  EXPECT_NEAR(d.prediction_lc[3], lc - 0.3, kTol);
  EXPECT_NEAR(d.prediction_lc[4], lc - 0.3 - d3, kTol);
}

TEST(GaDecode, ClampsAtZeroAndStaysThere) {
  // LC = 0.3, D1 = 0.2 (about), D2 = 0.3: N1 = 0.1, N2 would be -0.2 and is 0; D3.. at their
  // maxima cannot lift it again.
  std::vector<uint32_t> codes(17, 0xFFFF);
  codes[0] = 0;
  codes[1] = 43690;  // 2/3 of 65535: D1 = 0.2
  const Decoded d = Decode(ChromosomeLayout::Paper(), FromCodes(codes));
  EXPECT_NEAR(d.prediction_lc[1], 0.3, kTol);
  EXPECT_NEAR(d.prediction_lc[2], 0.1, kTol);
  for (size_t i = 3; i < 18; ++i) EXPECT_EQ(d.prediction_lc[i], 0.0) << i;
}

TEST(GaDecode, NearRtabmapDefaultWithinQuantisation) {
  // LC and Dk = N(k-1) - Nk from RTAB-Map's default curve; each variable is then off by at most
  // half a quantisation step, and Nk by at most the sum of the steps of LC, D1..Dk.
  const PredictionLc target = DefaultPredictionLc();
  const ChromosomeLayout layout = ChromosomeLayout::Paper();
  std::vector<double> variables = {target[1]};
  for (size_t k = 1; k <= 16; ++k) variables.push_back(target[k] - target[k + 1]);
  const Decoded d = Decode(layout, Encode(layout, variables));
  double bound = 0;
  for (size_t i = 0; i < 17; ++i) {
    const double step = QuantisationStep(layout.genes()[i]);
    EXPECT_LE(std::fabs(d.variables[i] - variables[i]), step / 2 * (1 + 1e-9)) << i;
    bound += step / 2;
    EXPECT_LE(std::fabs(d.prediction_lc[i + 1] - target[i + 1]), bound * (1 + 1e-9)) << i;
  }
  EXPECT_EQ(d.prediction_lc[0], 0.1);
  EXPECT_NEAR(d.prediction_lc[1], 0.36, 0.7 / 65535 / 2);
  EXPECT_NEAR(d.prediction_lc[2], 0.30, 0.7 / 65535 / 2 + 0.3 / 65535 / 2);
}

TEST(GaDecode, WrongLengthOrValueThrows) {
  const ChromosomeLayout layout = ChromosomeLayout::Paper();
  EXPECT_THROW(Decode(layout, Genome(271, 0)), std::invalid_argument);
  EXPECT_THROW(Decode(layout, Genome(273, 0)), std::invalid_argument);
  Genome genome(272, 0);
  genome[5] = 2;
  EXPECT_THROW(Decode(layout, genome), std::invalid_argument);
}

TEST(GaDecode, ExtendedGenesBecomeNamedParameters) {
  GaConfig config = DefaultConfig();
  config.extended = true;
  const ChromosomeLayout layout = ChromosomeLayout::FromConfig(config);
  // Zero curve, then LoopThr at max, STMSize at the code nearest 11.5 -> rounds, MinInliers
  // at min, RehearsalSimilarity at max, MaxFeatures at the midpoint code.
  Genome genome(272, 0);
  auto append = [&genome](uint32_t code) {
    for (int b = 15; b >= 0; --b) genome.push_back((code >> b) & 1);
  };
  append(0xFFFF);
  append(32768);  // 2 + 18 * 32768 / 65535 = 11.0001 -> 11
  append(0);
  append(0xFFFF);
  append(32767);  // 100 + 900 * 32767 / 65535 = 549.993 -> 550
  const Decoded d = Decode(layout, genome);
  ASSERT_EQ(d.parameters.size(), 5u);
  ASSERT_EQ(d.variables.size(), 22u);
  EXPECT_EQ(d.parameters[0].first, "Rtabmap/LoopThr");
  EXPECT_EQ(d.parameters[0].second, "0.5");
  EXPECT_EQ(d.parameters[1].first, "Mem/STMSize");
  EXPECT_EQ(d.parameters[1].second, "11");
  EXPECT_EQ(d.parameters[2].second, "6");
  EXPECT_EQ(d.parameters[3].second, "0.9");
  EXPECT_EQ(d.parameters[4].second, "550");
  EXPECT_EQ(d.variables[18], 11.0);
  EXPECT_EQ(d.variables[21], 550.0);
  // A double in between prints with enough digits to read back the same value.
  genome[272] = 0;  // LoopThr code 0x7FFF
  const Decoded half = Decode(layout, genome);
  EXPECT_EQ(std::stod(half.parameters[0].second), half.variables[17]);
  EXPECT_NEAR(half.variables[17], 0.02 + 0.48 * 32767.0 / 65535.0, kTol);
}

TEST(GaEncode, RoundTripsEveryCode) {
  const GeneRange gene{"x", -2, 3, false, 10};
  for (uint64_t code = 0; code < 1024; ++code) {
    EXPECT_EQ(EncodeGene(gene, DecodeGene(gene, code)), code);
  }
  EXPECT_EQ(EncodeGene(gene, -100), 0u);
  EXPECT_EQ(EncodeGene(gene, 100), 1023u);
  const GeneRange wide{"y", 0, 1, false, 32};
  EXPECT_EQ(DecodeGene(wide, 0xFFFFFFFFull), 1.0);
  EXPECT_EQ(EncodeGene(wide, 1.0), 0xFFFFFFFFull);
  EXPECT_THROW(Encode(ChromosomeLayout::Paper(), {0.5}), std::invalid_argument);
}

TEST(GaGenomeText, RoundTripAndRejectsOtherCharacters) {
  const Genome genome = {0, 1, 1, 0, 1};
  EXPECT_EQ(GenomeToString(genome), "01101");
  EXPECT_EQ(GenomeFromString("01101"), genome);
  EXPECT_TRUE(GenomeFromString("").empty());
  EXPECT_THROW(GenomeFromString("0120"), std::invalid_argument);
  EXPECT_THROW(GenomeFromString("01 0"), std::invalid_argument);
}

TEST(GaGenomeText, PredictionLcStringIsShortestRoundTrip) {
  EXPECT_EQ(PredictionLcString(DefaultPredictionLc()),
            "0.1 0.36 0.3 0.16 0.062 0.0151 0.00255 0.000324 2.5e-05 1.3e-06 4.8e-08 1.2e-09 "
            "1.9e-11 2.2e-13 1.7e-15 8.5e-18 2.9e-20 6.9e-23");
  const Decoded d = Decode(ChromosomeLayout::Paper(), Genome(272, 1));
  const std::string text = PredictionLcString(d.prediction_lc);
  size_t pos = 0;
  for (double v : d.prediction_lc) {
    size_t used = 0;
    EXPECT_EQ(std::stod(text.substr(pos), &used), v);
    pos += used + 1;
  }
}

TEST(GaGenomeText, DefaultCurveIsTheSlamDefault) {
  const PredictionLc curve = DefaultPredictionLc();
  for (size_t i = 0; i < 18; ++i) EXPECT_EQ(curve[i], params::kDefaultPredictionLc[i]) << i;
}

// evoloop's chromosome starts from RTAB-Map's defaults: its default individual must decode to
// them exactly, curve and every parameter, or the run could not stay where a user stands.
TEST(GaEvoloop, TheDefaultIndividualDecodesToRtabmapsDefaultsExactly) {
  for (const bool extensions : {false, true}) {
    const ChromosomeLayout layout =
        ChromosomeLayout::Make(CurveKind::kGaussian, EvoloopGenes(extensions));
    const Decoded d = Decode(layout, Encode(layout, DefaultVariables(layout)));
    for (size_t i = 0; i < 18; ++i) EXPECT_EQ(d.prediction_lc[i], params::kDefaultPredictionLc[i]);
    ASSERT_EQ(d.parameters.size(), EvoloopGenes(extensions).size());
    for (const auto& [name, value] : d.parameters) {
      EXPECT_EQ(value, params::DefaultValue(name)) << name;
    }
  }
}

// evoloop's second individual, the loosest corner, decodes to exactly the values its config
// names (every gene's quantisation hits its range's end), the rest at RTAB-Map's defaults.
TEST(GaEvoloop, TheSeedIndividualsDecodeExactly) {
  for (const bool extensions : {false, true}) {
    const GaConfig config = EvoloopConfig(extensions);
    ASSERT_EQ(config.seed_individuals.size(), 1u);
    const ChromosomeLayout layout = ChromosomeLayout::FromConfig(config);
    const params::KeyValues& seed = config.seed_individuals[0];
    const Decoded d = Decode(layout, Encode(layout, SeedVariables(layout, seed)));
    for (size_t i = 0; i < 18; ++i) EXPECT_EQ(d.prediction_lc[i], params::kDefaultPredictionLc[i]);
    size_t set = 0;
    for (const auto& [name, value] : d.parameters) {
      std::string want = params::DefaultValue(name);
      for (const params::KeyValue& kv : seed) {
        if (kv.key == name) want = kv.value, ++set;
      }
      if (want == "true" || want == "false") {
        EXPECT_EQ(value, want) << name;
      } else {
        EXPECT_EQ(std::stod(value), std::stod(want)) << name;  // "3e-04" is 0.0003
      }
    }
    EXPECT_EQ(set, seed.size());              // every named gene is one of the chromosome's
    EXPECT_EQ(set + 1, d.parameters.size());  // all but Rtabmap/LoopThr, which only goes stricter
  }
}

TEST(GaEvoloop, SeedVariablesRefusesWhatIsNoGeneValue) {
  const ChromosomeLayout layout = ChromosomeLayout::FromConfig(EvoloopConfig(false));
  EXPECT_THROW(SeedVariables(layout, {{"Evoloop/IcpVerification", "true"}}),
               std::invalid_argument);  // a gene only with the extensions
  EXPECT_THROW(SeedVariables(layout, {{"LC", "0.3"}}), std::invalid_argument);  // the curve's
  EXPECT_THROW(SeedVariables(layout, {{"Vis/MinInliers", "5"}}), std::invalid_argument);
  EXPECT_THROW(SeedVariables(layout, {{"Vis/MinInliers", "6x"}}), std::invalid_argument);
  EXPECT_THROW(SeedVariables(layout, {{"Vis/MinInliers", "6.5"}}), std::invalid_argument);
  EXPECT_THROW(SeedVariables(layout, {{"Vis/MinInliers", "nan"}}), std::invalid_argument);
  EXPECT_EQ(SeedVariables(layout, {}), DefaultVariables(layout));
}

TEST(GaEvoloop, GaussianCurveNarrowsAndWidens) {
  const PredictionLc d = DefaultPredictionLc();
  EXPECT_EQ(GaussianCurve(0.36, 1.0), d);
  const PredictionLc narrow = GaussianCurve(0.36, 0.5);
  const PredictionLc wide = GaussianCurve(0.36, 2.0);
  EXPECT_EQ(narrow[0], 0.1);
  EXPECT_EQ(narrow[1], 0.36);
  EXPECT_NEAR(narrow[2], 0.36 * std::pow(0.30 / 0.36, 2.0), 1e-15);
  EXPECT_NEAR(wide[2], 0.36 * std::sqrt(0.30 / 0.36), 1e-15);
  for (size_t k = 3; k < 18; ++k) {
    EXPECT_LT(narrow[k], d[k]) << k;
    EXPECT_GT(wide[k], d[k]) << k;
    EXPECT_LE(wide[k], wide[k - 1]) << k;  // still decreasing with the margin
  }
  const PredictionLc scaled = GaussianCurve(0.72, 1.0);
  for (size_t k = 1; k < 18; ++k) EXPECT_NEAR(scaled[k], 2 * d[k], 1e-15 * d[k] + 1e-300);
}

TEST(GaEvoloop, EveryRangeStartsAtTheDefault) {
  for (const GeneRange& gene : EvoloopGenes(true)) {
    const std::string text = params::DefaultValue(gene.name);
    const double value = text == "true" ? 1 : text == "false" ? 0 : std::stod(text);
    EXPECT_TRUE(value == gene.min || value == gene.max) << gene.name << " " << text;
  }
}

}  // namespace
}  // namespace evoloop::ga
