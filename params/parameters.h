#ifndef EVOLOOP_PARAMS_PARAMETERS_H_
#define EVOLOOP_PARAMS_PARAMETERS_H_

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace evoloop::params {

// Bayes/PredictionLC: VP, LC (self), then neighbour levels N1..N16 (graph margins 1..16).
inline constexpr int kPredictionLcSize = 18;
using PredictionLc = std::array<double, kPredictionLcSize>;

// RTAB-Map's default curve ("Gaussian-like, sigma=1.6").
inline constexpr PredictionLc kDefaultPredictionLc = {
    0.1,     0.36,    0.30,    0.16,    0.062,   0.0151,  0.00255, 0.000324, 2.5e-05,
    1.3e-06, 4.8e-08, 1.2e-09, 1.9e-11, 2.2e-13, 1.7e-15, 8.5e-18, 2.9e-20,  6.9e-23};

// The SLAM's parameters under RTAB-Map's names, grouped as RTAB-Map groups them. Defaults are
// RTAB-Map's (introlab/rtabmap 5fad2d2, corelib Parameters.h). The key of each field, its range
// and meaning are in the one table behind ParameterTable() (docs/parameters.md).
struct BayesParameters {
  PredictionLc prediction_lc = kDefaultPredictionLc;  // Bayes/PredictionLC
  double virtual_place_prior_thr = 0.9;               // Bayes/VirtualPlacePriorThr
  bool full_prediction_update = false;                // Bayes/FullPredictionUpdate
};

struct RtabmapParameters {
  double loop_thr = 0.11;                  // Rtabmap/LoopThr
  double loop_ratio = 0.0;                 // Rtabmap/LoopRatio
  double detection_rate = 1.0;             // Rtabmap/DetectionRate, Hz
  double time_thr = 0.0;                   // Rtabmap/TimeThr, ms
  int memory_thr = 0;                      // Rtabmap/MemoryThr
  int max_retrieved = 2;                   // Rtabmap/MaxRetrieved
  int virtual_place_likelihood_ratio = 0;  // Rtabmap/VirtualPlaceLikelihoodRatio
};

struct MemParameters {
  int stm_size = 10;                  // Mem/STMSize
  double rehearsal_similarity = 0.6;  // Mem/RehearsalSimilarity
  double recent_wm_ratio = 0.2;       // Mem/RecentWmRatio
};

struct KpParameters {
  int max_features = 500;              // Kp/MaxFeatures
  double nndr_ratio = 0.8;             // Kp/NndrRatio
  bool tf_idf_likelihood_used = true;  // Kp/TfIdfLikelihoodUsed
  double bad_sign_ratio = 0.5;         // Kp/BadSignRatio
};

struct VisParameters {
  int max_features = 1000;        // Vis/MaxFeatures
  int min_inliers = 20;           // Vis/MinInliers
  int iterations = 300;           // Vis/Iterations
  double pnp_reproj_error = 2.0;  // Vis/PnPReprojError, px
  double cor_nndr = 0.8;          // Vis/CorNNDR
};

struct RgbdParameters {
  bool enabled = true;                           // RGBD/Enabled
  double optimize_max_error = 3.0;               // RGBD/OptimizeMaxError
  double aggressive_loop_thr = 0.05;             // RGBD/AggressiveLoopThr
  double linear_update = 0.1;                    // RGBD/LinearUpdate, m
  double angular_update = 0.1;                   // RGBD/AngularUpdate, rad
  bool proximity_by_space = true;                // RGBD/ProximityBySpace
  double local_radius = 10.0;                    // RGBD/LocalRadius, m
  int proximity_max_graph_depth = 50;            // RGBD/ProximityMaxGraphDepth
  int proximity_max_paths = 3;                   // RGBD/ProximityMaxPaths
  double proximity_path_filtering_radius = 1.0;  // RGBD/ProximityPathFilteringRadius, m
  double proximity_angle = 45.0;                 // RGBD/ProximityAngle, deg
  bool proximity_odom_guess = false;             // RGBD/ProximityOdomGuess
};

struct GfttParameters {
  double quality_level = 0.001;  // GFTT/QualityLevel
  double min_distance = 7.0;     // GFTT/MinDistance, px
  int block_size = 3;            // GFTT/BlockSize
};

// evoloop's own keys; RTAB-Map ignores them.
struct EvoloopParameters {
  bool icp_verification = false;                 // Evoloop/IcpVerification
  double icp_voxel_size = 0.05;                  // Evoloop/IcpVoxelSize, m
  double icp_max_correspondence_distance = 0.1;  // Evoloop/IcpMaxCorrespondenceDistance, m
  int icp_max_iterations = 30;                   // Evoloop/IcpMaxIterations
  double icp_min_overlap = 0.6;                  // Evoloop/IcpMinOverlap
  double icp_max_fitness = 0.02;                 // Evoloop/IcpMaxFitness, m
  double icp_max_translation = 0.3;              // Evoloop/IcpMaxTranslation, m
  double icp_max_rotation = 0.35;                // Evoloop/IcpMaxRotation, rad
  double icp_min_constraint_ratio = 0.005;       // Evoloop/IcpMinConstraintRatio
  bool uniform_first_posterior = true;           // Evoloop/UniformFirstPosterior
  bool appearance_verification = true;           // Evoloop/AppearanceVerification
  int appearance_min_inliers = 12;               // Evoloop/AppearanceMinInliers
};

struct Parameters {
  BayesParameters bayes;
  RtabmapParameters rtabmap;
  MemParameters mem;
  KpParameters kp;
  VisParameters vis;
  RgbdParameters rgbd;
  GfttParameters gftt;
  EvoloopParameters evoloop;
};

// Every field compared exactly.
bool operator==(const Parameters& a, const Parameters& b);
inline bool operator!=(const Parameters& a, const Parameters& b) { return !(a == b); }

// One parameter as RTAB-Map passes it around: {"Rtabmap/LoopThr", "0.11"}.
struct KeyValue {
  std::string key;
  std::string value;
};
inline bool operator==(const KeyValue& a, const KeyValue& b) {
  return a.key == b.key && a.value == b.value;
}
using KeyValues = std::vector<KeyValue>;

enum class ParameterType { kBool, kInt, kDouble, kDoubleList };

// A row of the parameter table. Numbers (each value, for a list) lie in [min, max], or in
// (min, max] when min_open; an infinite bound is no bound.
struct ParameterInfo {
  std::string_view key;
  ParameterType type;
  double min;
  double max;
  bool min_open;
  std::string_view description;
};

// The one table of parameters, in the order ini files and docs list them.
const std::vector<ParameterInfo>& ParameterTable();
// The row of `key`, or nullptr for a name the table does not know.
const ParameterInfo* FindParameter(std::string_view key);
// RTAB-Map's default of `key` as an ini file writes it. Throws std::invalid_argument for an
// unknown key.
std::string DefaultValue(std::string_view key);
// Throws std::invalid_argument with one line naming the key and value when `value` is not a
// valid value of `key` (its type and range), or the key is unknown.
void CheckValue(std::string_view key, std::string_view value);
// Whether a number lies in the row's range.
bool InRange(const ParameterInfo& info, double value);
// The shortest text that reads back to the same double ("0.1", "2.5e-05"), in the C locale:
// how every number of the vocabulary is written.
std::string FormatDouble(double value);

// Presets: "default" (RTAB-Map's defaults) and "paper" (the paper's setting: Vis/MinInliers 8,
// everything else default). Throws std::invalid_argument for another name.
Parameters Preset(std::string_view name);
std::vector<std::string> PresetNames();

// Throws std::invalid_argument with a one-line message naming the first key whose value is
// invalid, and the value.
void Validate(const Parameters& parameters);

// base with every key/value applied in order (a later duplicate wins), then validated. Throws
// std::invalid_argument naming the key and value for an unknown key, an unparsable value or
// an invalid result; base itself is never changed.
Parameters WithValues(const Parameters& base, const KeyValues& values);

// "Key=value" with spaces around either allowed. Throws std::invalid_argument when there is
// no '=' or no key. The key is not checked against the table.
KeyValue ParseKeyValue(std::string_view text);

// The [Core] section of an RTAB-Map style ini file, in order. Keys may use RTAB-Map's '\'
// separator ("Bayes\PredictionLC"); a value in double quotes is read without them; RTAB-Map's
// "Version" entry is skipped. Other sections (RTAB-Map keeps GUI and camera settings there) and
// comment lines (# or ;) are ignored. Throws std::invalid_argument naming the line for a line
// that is not Key=value, a parameter above every section, an unknown or repeated key inside
// [Core], and for a file without a [Core] section. Values are not checked (WithValues does).
KeyValues ParseIni(std::string_view text);

// base with the [Core] values of an ini file applied (ParseIni then WithValues).
Parameters ParametersFromIni(std::string_view text, const Parameters& base = Parameters{});

// Command-line arguments split into RTAB-Map-style parameter pairs ("--Group/Name value" or
// "--Group/Name=value") and everything else, each in its original order.
struct ParameterArgs {
  KeyValues parameters;
  std::vector<std::string> rest;
};
// Throws std::invalid_argument when a "--Group/Name" is the last argument (no value).
ParameterArgs ExtractParameterArgs(const std::vector<std::string>& args);

// The value of one key as text, as ToIni writes it. Throws std::invalid_argument for an
// unknown key.
std::string FormatValue(const Parameters& parameters, std::string_view key);

// The 18 values separated by single spaces, each in the shortest form that reads back to the
// same double: ready to paste as RTAB-Map's Bayes/PredictionLC.
std::string FormatPredictionLc(const PredictionLc& curve);

// Every key in table order with its value.
KeyValues ToKeyValues(const Parameters& parameters);

struct IniWriteOptions {
  bool rtabmap_keys_only = false;  // leave out the Evoloop/ keys
};
// "[Core]" and one "Key=value" line per key, readable by RTAB-Map and by ParseIni; reading it
// back gives the same values bit for bit.
std::string ToIni(const Parameters& parameters, const IniWriteOptions& options = {});

// What Apply reports: ok, or why nothing was applied.
struct [[nodiscard]] Status {
  std::string error;  // one line; empty when ok
  bool ok() const { return error.empty(); }
};

// Applies the whole set or nothing: *parameters changes only when every key is known, every
// value parses and the resulting set is valid. This is how a parameter set from the GA is
// taken: an invalid set leaves the previous valid one in force.
Status Apply(const KeyValues& values, Parameters* parameters);

// The parameter table as Markdown (key, default, range, meaning), as in docs/parameters.md.
std::string ParameterTableMarkdown();

}  // namespace evoloop::params

#endif  // EVOLOOP_PARAMS_PARAMETERS_H_
