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
         a.bits == b.bits;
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

std::vector<GeneRange> DefaultExtendedGenes() {
  return {{"Rtabmap/LoopThr", 0.02, 0.5, false, 16},
          {"Mem/STMSize", 2, 20, true, 16},
          {"Vis/MinInliers", 6, 40, true, 16},
          {"Mem/RehearsalSimilarity", 0.2, 0.9, false, 16},
          {"Kp/MaxFeatures", 100, 1000, true, 16}};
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
}

ChromosomeLayout::ChromosomeLayout(std::vector<GeneRange> genes) : genes_(std::move(genes)) {
  std::set<std::string> names;
  for (size_t i = 0; i < genes_.size(); ++i) {
    const std::string key = i < kCurveVariables
                                ? genes_[i].name
                                : "extended_genes[" + std::to_string(i - kCurveVariables) + "]";
    ValidateGene(genes_[i], key);
    if (!names.insert(genes_[i].name).second) {
      throw std::invalid_argument(key + ".name '" + genes_[i].name + "' is used twice");
    }
    offsets_.push_back(bits_);
    bits_ += static_cast<size_t>(genes_[i].bits);
  }
}

ChromosomeLayout ChromosomeLayout::Paper() { return ChromosomeLayout(PaperGenes()); }

ChromosomeLayout ChromosomeLayout::Extended(const std::vector<GeneRange>& extra) {
  std::vector<GeneRange> genes = PaperGenes();
  genes.insert(genes.end(), extra.begin(), extra.end());
  return ChromosomeLayout(std::move(genes));
}

ChromosomeLayout ChromosomeLayout::FromConfig(const GaConfig& config) {
  return config.extended ? Extended(config.extended_genes) : Paper();
}

double DecodeGene(const GeneRange& gene, uint64_t code) {
  const double max_code = MaxCode(gene);
  const double u = static_cast<double>(code);
  // The top code gives max exactly; min + (max - min) * 1 can be one ulp off.
  double value = u >= max_code ? gene.max : gene.min + (gene.max - gene.min) * (u / max_code);
  if (gene.integer) value = std::round(value);
  return value;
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
  curve[0] = kVirtualPlacePrediction;
  curve[1] = decoded.variables[0];  // LC
  double level = curve[1];
  for (size_t k = 1; k < kCurveVariables; ++k) {
    level = std::max(0.0, level - decoded.variables[k]);  // Nk = N(k-1) - Dk, clamped at 0
    curve[k + 1] = level;
  }

  for (size_t i = kCurveVariables; i < genes.size(); ++i) {
    const double v = decoded.variables[i];
    decoded.parameters.emplace_back(genes[i].name,
                                    genes[i].integer ? FormatInteger(v) : FormatDouble(v));
  }
  return decoded;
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

std::string FormatDouble(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest
  return std::string(buffer, result.ptr);
}

std::string PredictionLcString(const PredictionLc& curve) {
  std::string text;
  for (double v : curve) {
    if (!text.empty()) text += ' ';
    text += FormatDouble(v);
  }
  return text;
}

PredictionLc DefaultPredictionLc() {
  return {0.1,     0.36,    0.30,    0.16,    0.062,   0.0151,  0.00255, 0.000324, 2.5e-05,
          1.3e-06, 4.8e-08, 1.2e-09, 1.9e-11, 2.2e-13, 1.7e-15, 8.5e-18, 2.9e-20,  6.9e-23};
}

}  // namespace evoloop::ga
