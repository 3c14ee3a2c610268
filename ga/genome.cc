#include "ga/genome.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

#include "ga/config.h"

namespace evoloop::ga {
namespace {

// Integer genes are rounded through long long; beyond 2^53 doubles skip integers anyway.
constexpr double kMaxIntegerBound = 9007199254740992.0;  // 2^53

double MaxCode(const GeneRange& gene) {
  return static_cast<double>((uint64_t{1} << gene.bits) - 1);
}

std::string FormatInteger(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), std::llround(value));
  return std::string(buffer, result.ptr);
}

}  // namespace

bool operator==(const GeneRange& a, const GeneRange& b) {
  return a.name == b.name && a.min == b.min && a.max == b.max && a.integer == b.integer &&
         a.bits == b.bits && a.decimals == b.decimals;
}

std::string CurveKindName(CurveKind kind) {
  switch (kind) {
    case CurveKind::kPaper:
      return "paper";
    case CurveKind::kGaussian:
      return "gaussian";
    case CurveKind::kDefault:
      return "default";
  }
  return "?";
}

CurveKind ParseCurveKind(const std::string& name) {
  for (CurveKind kind : {CurveKind::kPaper, CurveKind::kGaussian, CurveKind::kDefault}) {
    if (CurveKindName(kind) == name) return kind;
  }
  throw std::invalid_argument("unknown curve '" + name + "' (valid: paper, gaussian, default)");
}

std::vector<GeneRange> PaperGenes() {
  std::vector<GeneRange> genes = {{"LC", 0.3, 1.0, false, 16}};
  // Table 2: D1,D2 in [0, 0.3], D3,D4 in [0, 0.1], then each pair's bound is a tenth of the
  // previous one's; the literals are spelled out so each bound is the nearest double.
  constexpr double kPairMax[8] = {0.3, 0.1, 0.05, 0.005, 0.0005, 0.00005, 0.000005, 0.0000005};
  for (int k = 1; k <= 16; ++k) {
    genes.push_back({"D" + std::to_string(k), 0.0, kPairMax[(k - 1) / 2], false, 16});
  }
  return genes;
}

std::vector<GeneRange> GaussianCurveGenes() {
  return {{"LC", 0.2, 0.6, false, 6, 2}, {"width", 0.5, 2.0, false, 4, 1}};
}

std::vector<GeneRange> CurveGenes(CurveKind kind) {
  switch (kind) {
    case CurveKind::kPaper:
      return PaperGenes();
    case CurveKind::kGaussian:
      return GaussianCurveGenes();
    case CurveKind::kDefault:
      return {};
  }
  return {};
}

std::vector<GeneRange> DefaultExtendedGenes() {
  return {{"Rtabmap/LoopThr", 0.02, 0.5, false, 16},
          {"Mem/STMSize", 2, 20, true, 16},
          {"Vis/MinInliers", 6, 40, true, 16},
          {"Mem/RehearsalSimilarity", 0.2, 0.9, false, 16},
          {"Kp/MaxFeatures", 100, 1000, true, 16}};
}

std::vector<GeneRange> EvoloopGenes(bool extensions) {
  // Each range has RTAB-Map's default at one end and goes towards what can add loop closures
  // (looser verification, more and weaker features); the threshold only goes stricter, and the
  // GFTT corners only as weak and dense as the corridor's calibration part allows (docs/ga.md).
  std::vector<GeneRange> genes = {
      {"Rtabmap/LoopThr", 0.11, 0.2, false, 5, 3},
      {"Vis/MinInliers", 6, 20, true, 4},
      {"Vis/MaxFeatures", 1000, 2000, true, 3},
      {"Vis/PnPReprojError", 2.0, 5.0, false, 4, 1},
      {"Kp/MaxFeatures", 500, 1000, true, 3},
      {"GFTT/QualityLevel", 0.0003, 0.001, false, 3, 4},
      {"GFTT/MinDistance", 6, 7, true, 1},
      {"Mem/STMSize", 5, 10, true, 3},
  };
  if (extensions) {
    genes.push_back({"Evoloop/IcpVerification", 0, 1, true, 1});
    genes.push_back({"Evoloop/IcpMinOverlap", 0.3, 0.6, false, 4, 2});
    genes.push_back({"Evoloop/IcpMaxFitness", 0.02, 0.04, false, 4, 3});
  }
  return genes;
}

void ValidateGene(const GeneRange& gene, const std::string& key) {
  if (gene.name.empty()) throw std::invalid_argument(key + ".name must not be empty");
  if (!std::isfinite(gene.min)) {
    throw std::invalid_argument(key + ".min must be finite (got " + FormatDouble(gene.min) + ")");
  }
  if (!std::isfinite(gene.max)) {
    throw std::invalid_argument(key + ".max must be finite (got " + FormatDouble(gene.max) + ")");
  }
  if (!(gene.min < gene.max)) {
    throw std::invalid_argument(key + ".min must be less than max (got min " +
                                FormatDouble(gene.min) + ", max " + FormatDouble(gene.max) + ")");
  }
  if (gene.bits < 1 || gene.bits > 32) {
    throw std::invalid_argument(key + ".bits must be in 1..32 (got " + std::to_string(gene.bits) +
                                ")");
  }
  if (gene.integer &&
      (std::fabs(gene.min) > kMaxIntegerBound || std::fabs(gene.max) > kMaxIntegerBound)) {
    throw std::invalid_argument(key + ".min and max of an integer gene must lie within +-2^53");
  }
  if (gene.decimals < -1 || gene.decimals > 12) {
    throw std::invalid_argument(key + ".decimals must be in -1..12 (got " +
                                std::to_string(gene.decimals) + ")");
  }
}

void ValidateParameterGene(const GeneRange& gene, const std::string& key) {
  ValidateGene(gene, key);
  const params::ParameterInfo* info = params::FindParameter(gene.name);
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(key + " (" + gene.name + "): " + why);
  };
  if (info == nullptr) {
    fail("not a parameter the SLAM knows (docs/parameters.md lists them)");
  }
  switch (info->type) {
    case params::ParameterType::kBool:
      if (!gene.integer || gene.min != 0 || gene.max != 1 || gene.bits != 1)
        fail("a bool parameter is one integer bit from 0 to 1");
      break;
    case params::ParameterType::kInt:
      if (!gene.integer) fail("an integer parameter needs integer: true");
      break;
    case params::ParameterType::kDouble:
      break;
    case params::ParameterType::kDoubleList:
      fail("the curve is evolved through curve:, not as a gene");
  }
  for (const double bound : {gene.min, gene.max}) {
    if (!params::InRange(*info, bound)) {
      fail("the range [" + FormatDouble(gene.min) + ", " + FormatDouble(gene.max) +
           "] leaves the parameter's own (" + gene.name + " must be in " +
           (info->min_open ? "(" : "[") + FormatDouble(info->min) + ", " + FormatDouble(info->max) +
           "])");
    }
  }
}

ChromosomeLayout::ChromosomeLayout(CurveKind curve, std::vector<GeneRange> genes)
    : curve_(curve), curve_variables_(CurveGenes(curve).size()), genes_(std::move(genes)) {
  std::set<std::string> names;
  for (size_t i = 0; i < genes_.size(); ++i) {
    const bool curve_gene = i < curve_variables_;
    const std::string key = curve_gene
                                ? genes_[i].name
                                : "extended_genes[" + std::to_string(i - curve_variables_) + "]";
    if (curve_gene) {
      ValidateGene(genes_[i], key);
    } else {
      ValidateParameterGene(genes_[i], key);
    }
    if (!names.insert(genes_[i].name).second) {
      throw std::invalid_argument(key + ".name '" + genes_[i].name + "' is used twice");
    }
    offsets_.push_back(bits_);
    bits_ += static_cast<size_t>(genes_[i].bits);
  }
}

ChromosomeLayout ChromosomeLayout::Paper() { return Make(CurveKind::kPaper, {}); }

ChromosomeLayout ChromosomeLayout::Extended(const std::vector<GeneRange>& extra) {
  return Make(CurveKind::kPaper, extra);
}

ChromosomeLayout ChromosomeLayout::Make(CurveKind curve,
                                        const std::vector<GeneRange>& parameter_genes) {
  std::vector<GeneRange> genes = CurveGenes(curve);
  genes.insert(genes.end(), parameter_genes.begin(), parameter_genes.end());
  return ChromosomeLayout(curve, std::move(genes));
}

ChromosomeLayout ChromosomeLayout::FromConfig(const GaConfig& config) {
  return Make(config.curve, config.extended ? config.extended_genes : std::vector<GeneRange>{});
}

double DecodeGene(const GeneRange& gene, uint64_t code) {
  const double max_code = MaxCode(gene);
  const double u = static_cast<double>(code);
  // The top code gives max exactly; min + (max - min) * 1 can be one ulp off.
  double value = u >= max_code ? gene.max : gene.min + (gene.max - gene.min) * (u / max_code);
  if (gene.integer) {
    value = std::round(value);
  } else if (gene.decimals >= 0) {
    // k / 10^d is the double nearest to the decimal value, so 0.11 comes out as 0.11.
    const double scale = std::pow(10.0, gene.decimals);
    value = std::clamp(std::round(value * scale) / scale, gene.min, gene.max);
  }
  return value;
}

PredictionLc GaussianCurve(double lc, double width) {
  const PredictionLc& d = params::kDefaultPredictionLc;
  PredictionLc curve{};
  curve[0] = kVirtualPlacePrediction;
  curve[1] = lc;
  // (lc / d0) * dk^(1/w) * d0^(1 - 1/w) is lc * (dk / d0)^(1/w), written so that w = 1 and
  // lc = d0 reproduce dk exactly.
  const double inverse = 1.0 / width;
  for (size_t k = 2; k < curve.size(); ++k) {
    curve[k] = std::min(1.0, (lc / d[1]) * std::pow(d[k], inverse) * std::pow(d[1], 1.0 - inverse));
  }
  return curve;
}

uint64_t EncodeGene(const GeneRange& gene, double value) {
  const double max_code = MaxCode(gene);
  const double t = (value - gene.min) / (gene.max - gene.min);
  const double code = std::round(std::clamp(t, 0.0, 1.0) * max_code);
  return static_cast<uint64_t>(code);
}

double QuantisationStep(const GeneRange& gene) { return (gene.max - gene.min) / MaxCode(gene); }

Decoded Decode(const ChromosomeLayout& layout, const Genome& genome) {
  if (genome.size() != layout.bits()) {
    throw std::invalid_argument("genome has " + std::to_string(genome.size()) +
                                " genes, the layout " + std::to_string(layout.bits()));
  }
  Decoded decoded;
  const std::vector<GeneRange>& genes = layout.genes();
  for (size_t i = 0; i < genes.size(); ++i) {
    uint64_t code = 0;
    const size_t begin = layout.offset(i);
    for (size_t b = begin; b < begin + static_cast<size_t>(genes[i].bits); ++b) {
      if (genome[b] > 1) {
        throw std::invalid_argument("gene " + std::to_string(b) + " is " +
                                    std::to_string(genome[b]) + ", not 0 or 1");
      }
      code = (code << 1) | genome[b];  // MSB first
    }
    decoded.variables.push_back(DecodeGene(genes[i], code));
  }

  PredictionLc& curve = decoded.prediction_lc;
  switch (layout.curve()) {
    case CurveKind::kPaper: {
      curve[0] = kVirtualPlacePrediction;
      curve[1] = decoded.variables[0];  // LC
      double level = curve[1];
      for (size_t k = 1; k < layout.curve_variables(); ++k) {
        level = std::max(0.0, level - decoded.variables[k]);  // Nk = N(k-1) - Dk, clamped at 0
        curve[k + 1] = level;
      }
      break;
    }
    case CurveKind::kGaussian:
      curve = GaussianCurve(decoded.variables[0], decoded.variables[1]);
      break;
    case CurveKind::kDefault:
      curve = DefaultPredictionLc();
      break;
  }

  for (size_t i = layout.curve_variables(); i < genes.size(); ++i) {
    const double v = decoded.variables[i];
    const params::ParameterInfo* info = params::FindParameter(genes[i].name);
    std::string text;
    if (info != nullptr && info->type == params::ParameterType::kBool) {
      text = v != 0.0 ? "true" : "false";
    } else {
      text = genes[i].integer ? FormatInteger(v) : FormatDouble(v);
    }
    decoded.parameters.emplace_back(genes[i].name, text);
  }
  return decoded;
}

std::vector<double> DefaultVariables(const ChromosomeLayout& layout) {
  std::vector<double> values;
  const PredictionLc d = DefaultPredictionLc();
  switch (layout.curve()) {
    case CurveKind::kPaper:
      values.push_back(d[1]);
      for (size_t k = 2; k < d.size(); ++k) values.push_back(d[k - 1] - d[k]);  // Dk
      break;
    case CurveKind::kGaussian:
      values = {d[1], 1.0};
      break;
    case CurveKind::kDefault:
      break;
  }
  const std::vector<GeneRange>& genes = layout.genes();
  for (size_t i = layout.curve_variables(); i < genes.size(); ++i) {
    const std::string text = params::DefaultValue(genes[i].name);
    double value = text == "true" ? 1.0 : 0.0;
    if (text != "true" && text != "false")
      std::from_chars(text.data(), text.data() + text.size(), value);
    values.push_back(std::clamp(value, genes[i].min, genes[i].max));
  }
  return values;
}

std::vector<double> SeedVariables(const ChromosomeLayout& layout, const params::KeyValues& values) {
  std::vector<double> variables = DefaultVariables(layout);
  const std::vector<GeneRange>& genes = layout.genes();
  for (const params::KeyValue& kv : values) {
    size_t i = layout.curve_variables();
    while (i < genes.size() && genes[i].name != kv.key) ++i;
    if (i == genes.size()) throw std::invalid_argument(kv.key + ": not a parameter gene");
    double value = 0;
    if (kv.value == "true" || kv.value == "false") {
      value = kv.value == "true" ? 1 : 0;
    } else {
      const char* end = kv.value.data() + kv.value.size();
      const auto [ptr, ec] = std::from_chars(kv.value.data(), end, value);
      if (ec != std::errc() || ptr != end || !std::isfinite(value))
        throw std::invalid_argument(kv.key + ": '" + kv.value + "' is not a number");
    }
    if (genes[i].integer && value != std::floor(value)) {
      throw std::invalid_argument(kv.key + ": " + kv.value + " is not an integer");
    }
    if (value < genes[i].min || value > genes[i].max) {
      throw std::invalid_argument(kv.key + ": " + kv.value + " lies outside its gene's range [" +
                                  FormatDouble(genes[i].min) + ", " + FormatDouble(genes[i].max) +
                                  "]");
    }
    variables[i] = value;
  }
  return variables;
}

Genome Encode(const ChromosomeLayout& layout, const std::vector<double>& variables) {
  const std::vector<GeneRange>& genes = layout.genes();
  if (variables.size() != genes.size()) {
    throw std::invalid_argument("Encode: " + std::to_string(variables.size()) +
                                " values for a layout of " + std::to_string(genes.size()) +
                                " variables");
  }
  Genome genome;
  genome.reserve(layout.bits());
  for (size_t i = 0; i < genes.size(); ++i) {
    const uint64_t code = EncodeGene(genes[i], variables[i]);
    for (int b = genes[i].bits - 1; b >= 0; --b) {
      genome.push_back(static_cast<uint8_t>((code >> b) & 1));
    }
  }
  return genome;
}

std::string GenomeToString(const Genome& genome) {
  std::string text(genome.size(), '0');
  for (size_t i = 0; i < genome.size(); ++i) {
    if (genome[i] > 1) {
      throw std::invalid_argument("gene " + std::to_string(i) + " is " + std::to_string(genome[i]) +
                                  ", not 0 or 1");
    }
    if (genome[i]) text[i] = '1';
  }
  return text;
}

Genome GenomeFromString(const std::string& text) {
  Genome genome(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '0' && text[i] != '1') {
      throw std::invalid_argument("genome text has '" + std::string(1, text[i]) + "' at position " +
                                  std::to_string(i) + ", expected 0 or 1");
    }
    genome[i] = text[i] == '1';
  }
  return genome;
}

}  // namespace evoloop::ga
