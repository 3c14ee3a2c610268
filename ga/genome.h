#ifndef EVOLOOP_GA_GENOME_H_
#define EVOLOOP_GA_GENOME_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "params/parameters.h"

namespace evoloop::ga {

struct GaConfig;

// One variable of the chromosome: `bits` genes read as an unsigned integer u, MSB first,
// decoded linearly to min + (max - min) * u / (2^bits - 1); integer variables are then
// rounded to the nearest integer, others to `decimals` decimal places when decimals >= 0 (so
// that a round value such as RTAB-Map's default 0.11 is a value the gene can take exactly).
struct GeneRange {
  std::string name;
  double min = 0;
  double max = 1;
  bool integer = false;
  int bits = 16;
  int decimals = -1;  // -1: no rounding
};
bool operator==(const GeneRange& a, const GeneRange& b);
inline bool operator!=(const GeneRange& a, const GeneRange& b) { return !(a == b); }

// Bayes/PredictionLC: VP, LC, N1..N16 (the vocabulary's type).
inline constexpr size_t kPredictionLcSize = params::kPredictionLcSize;
using PredictionLc = params::PredictionLc;
// The paper evolves the curve only; the virtual place's prior stays at RTAB-Map's 0.1.
inline constexpr double kVirtualPlacePrediction = 0.1;

// How the chromosome encodes Bayes/PredictionLC.
//  - kPaper: the paper's LC, D1..D16 (Table 2), N1 = LC - D1, Nk = N(k-1) - Dk clamped at 0.
//  - kGaussian: LC and a width w that reshapes RTAB-Map's own curve: Nk = LC * (Dk / D0)^(1/w)
//    with Dk RTAB-Map's default levels and D0 its LC (0.36). w = 1 keeps RTAB-Map's shape
//    (LC 0.36 and w 1 give its default bit for bit), w < 1 narrows it towards the paper's
//    evolved "LC and N1 only", w > 1 widens it. Two genes where the paper needs 17.
//  - kDefault: RTAB-Map's default curve, not evolved.
enum class CurveKind { kPaper, kGaussian, kDefault };
// "paper", "gaussian", "default"; ParseCurveKind throws std::invalid_argument naming the text.
std::string CurveKindName(CurveKind kind);
CurveKind ParseCurveKind(const std::string& name);

// LC [0.3, 1], D1..D16 in pairs shrinking tenfold from [0, 0.3] (the paper's Table 2), each
// 16 bits.
std::vector<GeneRange> PaperGenes();
// kGaussian's two variables: LC [0.2, 0.6] to 2 decimals and width [0.5, 2] to 1 decimal, so
// that RTAB-Map's 0.36 and 1 are values they take exactly.
std::vector<GeneRange> GaussianCurveGenes();
// The curve variables of a kind (none for kDefault).
std::vector<GeneRange> CurveGenes(CurveKind kind);
// The paper mode's extended genes (--extended): Rtabmap/LoopThr [0.02, 0.5], Mem/STMSize
// [2, 20], Vis/MinInliers [6, 40], Mem/RehearsalSimilarity [0.2, 0.9], Kp/MaxFeatures
// [100, 1000].
std::vector<GeneRange> DefaultExtendedGenes();

// evoloop's parameter genes (docs/ga.md has each range and why). RTAB-Map's own parameters:
// Rtabmap/LoopThr (never below RTAB-Map's 0.11: a looser threshold's false closures are what
// verification hides in RGB-D and lets through on plain images), Vis/MinInliers, Vis/MaxFeatures,
// Vis/PnPReprojError, Kp/MaxFeatures, GFTT/QualityLevel, GFTT/MinDistance, Mem/STMSize; with
// `extensions` also Evoloop/IcpVerification, Evoloop/IcpMinOverlap and Evoloop/IcpMaxFitness.
std::vector<GeneRange> EvoloopGenes(bool extensions);

// Throws std::invalid_argument with one line naming `key` (e.g. "extended_genes[2]") when the
// name is empty, a bound is not finite, min >= max, bits is outside 1..32 or decimals outside
// -1..12.
void ValidateGene(const GeneRange& gene, const std::string& key);
// ValidateGene, and for a parameter gene (one named after a parameter) the vocabulary's
// rules: a known name, a range inside the parameter's, integer genes for integer parameters,
// and a bool parameter as one bit from 0 to 1. One line naming `key`.
void ValidateParameterGene(const GeneRange& gene, const std::string& key);

// One 0/1 byte per gene.
using Genome = std::vector<uint8_t>;

// Where each variable sits in the genome: the curve's variables (CurveGenes(curve)), then the
// parameter genes, each named after an RTAB-Map (or Evoloop/) parameter.
class ChromosomeLayout {
 public:
  // The paper's 272 genes.
  static ChromosomeLayout Paper();
  // The paper's genes followed by `extra`; throws std::invalid_argument for an invalid gene or
  // a name used twice.
  static ChromosomeLayout Extended(const std::vector<GeneRange>& extra);
  // The curve's variables followed by `parameter_genes` (ValidateParameterGene each).
  static ChromosomeLayout Make(CurveKind curve, const std::vector<GeneRange>& parameter_genes);
  // Make(config.curve, config.extended ? config.extended_genes : none).
  static ChromosomeLayout FromConfig(const GaConfig& config);

  CurveKind curve() const { return curve_; }
  size_t curve_variables() const { return curve_variables_; }
  size_t bits() const { return bits_; }
  const std::vector<GeneRange>& genes() const { return genes_; }
  // Index of the first bit of genes()[gene].
  size_t offset(size_t gene) const { return offsets_.at(gene); }

 private:
  ChromosomeLayout(CurveKind curve, std::vector<GeneRange> genes);

  CurveKind curve_ = CurveKind::kPaper;
  size_t curve_variables_ = 0;
  std::vector<GeneRange> genes_;
  std::vector<size_t> offsets_;
  size_t bits_ = 0;
};

struct Decoded {
  PredictionLc prediction_lc{};  // VP, LC, N1..N16
  // The parameter genes under their names, as RTAB-Map takes them: integers without decimals,
  // bools as true or false, doubles in the shortest text that reads back to the same value.
  std::vector<std::pair<std::string, std::string>> parameters;
  // One value per gene of the layout: the curve's variables, then the parameter genes
  // (integers already rounded).
  std::vector<double> variables;
};

// The curve from the layout's kind (see CurveKind) and the parameters. Throws
// std::invalid_argument when the genome's length is not layout.bits() or a gene is not 0 or 1.
Decoded Decode(const ChromosomeLayout& layout, const Genome& genome);

// The variables (one per gene) nearest to RTAB-Map's defaults: the default curve (exactly for
// kGaussian; to the nearest codes for kPaper) and each parameter's default, clamped into its
// gene's range. Encode(layout, DefaultVariables(layout)) is the "RTAB-Map default" individual.
std::vector<double> DefaultVariables(const ChromosomeLayout& layout);
// DefaultVariables with the named parameter genes set to the given values (true/false for 1/0).
// Throws std::invalid_argument "NAME: why" for a name that is no parameter gene, a value that
// is no number (no integer for an integer gene) or lies outside the gene's range.
std::vector<double> SeedVariables(const ChromosomeLayout& layout, const params::KeyValues& values);
// kGaussian's curve for LC and width.
PredictionLc GaussianCurve(double lc, double width);

// The value of one variable whose genes read as `code`.
double DecodeGene(const GeneRange& gene, uint64_t code);
// The code whose value is nearest to `value` (clamped into [min, max]).
uint64_t EncodeGene(const GeneRange& gene, double value);
// The distance between neighbouring codes' values: (max - min) / (2^bits - 1).
double QuantisationStep(const GeneRange& gene);
// The genome whose variables are nearest to `variables` (one per gene of the layout); throws
// std::invalid_argument for a wrong count. Used to seed runs and to test decoding.
Genome Encode(const ChromosomeLayout& layout, const std::vector<double>& variables);

// "0101...", one character per gene; GenomeFromString throws std::invalid_argument for any
// other character.
std::string GenomeToString(const Genome& genome);
Genome GenomeFromString(const std::string& text);

// The shortest text that reads back to the same double ("0.1", "2.5e-05"); the vocabulary's.
inline std::string FormatDouble(double value) { return params::FormatDouble(value); }
// The 18 values separated by single spaces, ready to paste as Bayes/PredictionLC.
inline std::string PredictionLcString(const PredictionLc& curve) {
  return params::FormatPredictionLc(curve);
}
// RTAB-Map's default Bayes/PredictionLC.
inline PredictionLc DefaultPredictionLc() { return params::kDefaultPredictionLc; }

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_GENOME_H_
