#ifndef EVOLOOP_GA_GENOME_H_
#define EVOLOOP_GA_GENOME_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace evoloop::ga {

struct GaConfig;

// One variable of the chromosome: `bits` genes read as an unsigned integer u, MSB first,
// decoded linearly to min + (max - min) * u / (2^bits - 1); integer variables are then
// rounded to the nearest integer.
struct GeneRange {
  std::string name;
  double min = 0;
  double max = 1;
  bool integer = false;
  int bits = 16;
};
bool operator==(const GeneRange& a, const GeneRange& b);
inline bool operator!=(const GeneRange& a, const GeneRange& b) { return !(a == b); }

// Bayes/PredictionLC: VP, LC, N1..N16.
inline constexpr size_t kPredictionLcSize = 18;
using PredictionLc = std::array<double, kPredictionLcSize>;
// The paper's curve variables LC, D1..D16 lead every chromosome.
inline constexpr size_t kCurveVariables = 17;
// The paper evolves the curve only; the virtual place's prior stays at RTAB-Map's 0.1.
inline constexpr double kVirtualPlacePrediction = 0.1;

// LC [0.3, 1], D1..D16 in pairs shrinking tenfold from [0, 0.3] (the paper's Table 2), each
// 16 bits.
std::vector<GeneRange> PaperGenes();
// The extended chromosome's default genes: Rtabmap/LoopThr [0.02, 0.5], Mem/STMSize [2, 20],
// Vis/MinInliers [6, 40], Mem/RehearsalSimilarity [0.2, 0.9], Kp/MaxFeatures [100, 1000].
std::vector<GeneRange> DefaultExtendedGenes();

// Throws std::invalid_argument with one line naming `key` (e.g. "extended_genes[2]") when the
// name is empty, a bound is not finite, min >= max or bits is outside 1..32.
void ValidateGene(const GeneRange& gene, const std::string& key);

// One 0/1 byte per gene.
using Genome = std::vector<uint8_t>;

// Where each variable sits in the genome: the 17 curve variables, then any extended ones.
class ChromosomeLayout {
 public:
  // The paper's 272 genes.
  static ChromosomeLayout Paper();
  // The paper's genes followed by `extra`; throws std::invalid_argument for an invalid gene or
  // a name used twice.
  static ChromosomeLayout Extended(const std::vector<GeneRange>& extra);
  // Paper() or Extended(config.extended_genes), as config.extended says.
  static ChromosomeLayout FromConfig(const GaConfig& config);

  size_t bits() const { return bits_; }
  const std::vector<GeneRange>& genes() const { return genes_; }
  // Index of the first bit of genes()[gene].
  size_t offset(size_t gene) const { return offsets_.at(gene); }

 private:
  explicit ChromosomeLayout(std::vector<GeneRange> genes);

  std::vector<GeneRange> genes_;
  std::vector<size_t> offsets_;
  size_t bits_ = 0;
};

struct Decoded {
  PredictionLc prediction_lc{};  // VP, LC, N1..N16
  // The extended genes under their names, as RTAB-Map takes them: integers without decimals,
  // doubles in the shortest text that reads back to the same value. Empty for the paper.
  std::vector<std::pair<std::string, std::string>> parameters;
  // One value per gene of the layout: LC, D1..D16, then extended (integers already rounded).
  std::vector<double> variables;
};

// N1 = LC - D1, Nk = N(k-1) - Dk, each clamped at 0. Throws std::invalid_argument when the
// genome's length is not layout.bits() or a gene is not 0 or 1.
Decoded Decode(const ChromosomeLayout& layout, const Genome& genome);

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

// The shortest text that reads back to the same double ("0.1", "2.5e-05").
std::string FormatDouble(double value);
// The 18 values separated by single spaces, ready to paste as Bayes/PredictionLC.
std::string PredictionLcString(const PredictionLc& curve);
// RTAB-Map's default Bayes/PredictionLC.
PredictionLc DefaultPredictionLc();

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_GENOME_H_
