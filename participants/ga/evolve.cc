// `evoloop-ga evolve`: the ask/tell engine driven by evaluations on the robots, with every
// result logged and the state checkpointed after each one, so that --resume continues without
// repeating or losing an evaluation.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ga/atomic_file.h"
#include "ga/engine.h"
#include "ga/plots.h"
#include "ga/run_files.h"
#include "participants/common/qos.h"
#include "participants/common/ros_time.h"
#include "participants/common/topic_names.h"
#include "participants/common/writer.h"
#include "participants/ga/commands.h"
#include "participants/ga/dispatcher.h"
#include "participants/ga/run_support.h"

namespace evoloop {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string EvaluationId(int generation, int index) {
  return "g" + std::to_string(generation) + "-i" + std::to_string(index);
}

// One candidate's episode: "g1-i2" when each candidate has one episode, else "g1-i2-e0".
std::string EpisodeId(int generation, int index, int episode, size_t episodes) {
  const std::string id = EvaluationId(generation, index);
  return episodes == 1 ? id : id + "-e" + std::to_string(episode);
}

using CandidateKey = std::pair<int, int>;  // generation, index

// Everything a run keeps besides the engine: written into checkpoint.json with it.
struct RunState {
  std::string run_id;
  ga::GaConfig config;
  EpisodeOptions episode;
  double elapsed_before_s = 0;  // wall time of earlier sessions of this run
};

nlohmann::json Checkpoint(const RunState& run, const ga::Engine& engine, double elapsed_s,
                          size_t evaluations) {
  return {{"format", "evoloop-ga-checkpoint"},
          {"version", 1},
          {"run_id", run.run_id},
          {"config_yaml", ga::ToYaml(run.config)},
          {"episode",
           {{"turns", run.episode.turns}, {"angular_speed_deg", run.episode.angular_speed_deg}}},
          {"elapsed_s", elapsed_s},
          {"evaluations_logged", evaluations},
          {"engine", engine.ToJson()}};
}

class Evolution {
 public:
  Evolution(dds::Participant& participant, const EvolveOptions& options)
      : participant_(participant), options_(options), dir_(options.out_dir) {}

  int Run(ShutdownSignal& shutdown);

 private:
  void Start();
  // Removes what Start wrote, for a run that never reached a robot: the next try with the
  // same --out must not find "a run already" that has nothing in it.
  void DiscardUnstartedRun();
  void Resume();
  Job MakeJob(const ga::Individual& individual, int episode) const;
  void Submit(const ga::Individual& individual, bool adopt);
  void Record(const JobOutcome& outcome);
  size_t episodes_per_candidate() const { return run_.config.evaluation.start_headings_deg.size(); }
  int EpisodesLogged() const;
  void WriteSummaries();
  void PublishProgress(bool finished);

  dds::Participant& participant_;
  EvolveOptions options_;
  fs::path dir_;
  bool created_dir_ = false;  // Start made dir_ (it did not exist before)
  RunState run_;
  ga::ChromosomeLayout layout_ = ga::ChromosomeLayout::Paper();
  std::optional<ga::Engine> engine_;
  struct InFlight {
    ga::Individual individual;
    int episode = 0;
  };
  std::map<std::string, InFlight> in_flight_;  // by evaluation id
  // Episode fitnesses of the candidates of the current generation, until all are in.
  std::map<CandidateKey, std::map<int, double>> episode_fitness_;
  std::vector<ga::EvaluationRecord> records_;
  std::unique_ptr<ga::EvaluationLog> log_;
  Clock::time_point started_ = Clock::now();
  std::unique_ptr<dds::Writer<evoloop_msgs::msg::GaProgressPubSubType>> progress_;
  std::unique_ptr<Dispatcher> dispatcher_;
};

void Evolution::Start() {
  if (fs::exists(dir_ / "checkpoint.json")) {
    throw std::runtime_error(
        "'" + dir_.string() +
        "' holds a run already: use --resume to continue it, or another --out");
  }
  created_dir_ = !fs::exists(dir_);
  fs::create_directories(dir_);
  run_.run_id = MakeRunId(options_.config.ga.seed);
  run_.config = options_.config;
  run_.episode = options_.episode;
  layout_ = ga::ChromosomeLayout::FromConfig(run_.config);
  std::vector<ga::Genome> seeds;
  if (run_.config.ga.seed_with_defaults) {
    seeds.push_back(ga::Encode(layout_, ga::DefaultVariables(layout_)));
  }
  for (const params::KeyValues& values : run_.config.seed_individuals) {
    seeds.push_back(ga::Encode(layout_, ga::SeedVariables(layout_, values)));
  }
  engine_.emplace(run_.config.ga, layout_.bits(), seeds);
  ga::WriteFileAtomically((dir_ / "config.yaml").string(), ga::ToYaml(run_.config));
  log_ = std::make_unique<ga::EvaluationLog>((dir_ / "evaluations.jsonl").string());
  // Resumable from the first moment: a run that fails on its first evaluation continues too.
  ga::WriteFileAtomically((dir_ / "checkpoint.json").string(),
                          Checkpoint(run_, *engine_, 0.0, 0).dump(1));
}

void Evolution::DiscardUnstartedRun() {
  log_.reset();
  std::error_code ec;
  for (const char* file : {"checkpoint.json", "config.yaml", "evaluations.jsonl"})
    fs::remove(dir_ / file, ec);
  if (created_dir_) fs::remove(dir_, ec);  // only when empty: never what someone else put there
}

void Evolution::Resume() {
  const fs::path path = dir_ / "checkpoint.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("no checkpoint to resume: '" + path.string() + "' is missing");
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(in);
    if (state.at("format") != "evoloop-ga-checkpoint" || state.at("version") != 1)
      throw std::invalid_argument("not an evoloop-ga checkpoint of version 1");
    run_.run_id = state.at("run_id").get<std::string>();
    run_.config = ga::ParseConfig(state.at("config_yaml").get<std::string>(), path.string());
    run_.episode.turns = state.at("episode").at("turns").get<double>();
    run_.episode.angular_speed_deg = state.at("episode").at("angular_speed_deg").get<double>();
    run_.episode.wait_for_robots_s = options_.episode.wait_for_robots_s;
    run_.elapsed_before_s = state.at("elapsed_s").get<double>();
    layout_ = ga::ChromosomeLayout::FromConfig(run_.config);
    engine_.emplace(ga::Engine::FromJson(state.at("engine")));
    if (engine_->genome_bits() != layout_.bits())
      throw std::invalid_argument("engine genome length disagrees with the config");
  } catch (const std::exception& e) {
    throw std::runtime_error("corrupt checkpoint '" + path.string() + "': " + e.what());
  }
  std::vector<std::string> warnings;
  records_ = ga::EvaluationLog::Read((dir_ / "evaluations.jsonl").string(), &warnings);
  for (const auto& w : warnings) spdlog::warn("{}", w);
  log_ = std::make_unique<ga::EvaluationLog>((dir_ / "evaluations.jsonl").string());
  // Episodes logged just before a crash, but not yet in the checkpoint: take them now, and
  // tell the candidates whose episodes are all in.
  const int generation = engine_->generation();
  for (const ga::EvaluationRecord& r : records_) {
    if (r.run_id != run_.run_id || r.generation != generation) continue;
    if (engine_->Finished() || engine_->FitnessOf(r.index)) continue;
    episode_fitness_[{r.generation, r.index}][r.episode] = r.fitness;
    spdlog::info("{}: taken from the log", r.evaluation_id);
  }
  for (auto it = episode_fitness_.begin(); it != episode_fitness_.end();) {
    if (it->second.size() < episodes_per_candidate()) {
      ++it;
      continue;
    }
    double sum = 0;
    for (const auto& [episode, fitness] : it->second) sum += fitness;
    engine_->Tell(it->first.first, it->first.second,
                  sum / static_cast<double>(episodes_per_candidate()));
    it = episode_fitness_.erase(it);
  }
  spdlog::info("resuming run {}: generation {}/{}, {} of {} evaluations done", run_.run_id,
               engine_->generation() + 1, run_.config.ga.generations, engine_->evaluations_done(),
               engine_->evaluations_total());
}

Job Evolution::MakeJob(const ga::Individual& individual, int episode) const {
  const ga::Decoded d = ga::Decode(layout_, individual.genome);
  const ga::EvaluationOptions& evaluation = run_.config.evaluation;
  Job job;
  job.evaluation_id =
      EpisodeId(individual.generation, individual.index, episode, episodes_per_candidate());
  job.prediction_lc = d.prediction_lc;
  job.parameters = d.parameters;
  for (const ga::FixedParameter& f : run_.config.fixed_parameters) {
    job.parameters.emplace_back(f.name, f.value);
  }
  // One episode per candidate: its own noise, as every run of a real robot differs. Several:
  // episode k of every candidate the same, so that candidates are compared on equal terms.
  if (evaluation.same_noise) {
    job.noise_seed = NoiseSeed(run_.config.ga.seed, "evolve", 0, 0);
  } else if (episodes_per_candidate() == 1) {
    job.noise_seed =
        NoiseSeed(run_.config.ga.seed, "evolve", individual.generation, individual.index);
  } else {
    job.noise_seed = NoiseSeed(run_.config.ga.seed, "evolve-episode", episode, 0);
  }
  job.start_yaw = evaluation.start_headings_deg.at(static_cast<size_t>(episode)) * M_PI / 180.0;
  return job;
}

void Evolution::Submit(const ga::Individual& individual, bool adopt) {
  const auto& done = episode_fitness_[{individual.generation, individual.index}];
  for (int episode = 0; episode < static_cast<int>(episodes_per_candidate()); ++episode) {
    if (done.count(episode) > 0) continue;  // logged before a restart
    const Job job = MakeJob(individual, episode);
    in_flight_[job.evaluation_id] = InFlight{individual, episode};
    // After a restart a robot may still run it, or its durable result be on its way.
    if (adopt) {
      dispatcher_->Adopt(job);
    } else {
      dispatcher_->Submit(job);
    }
  }
}

int Evolution::EpisodesLogged() const {
  int n = 0;
  for (const auto& r : records_) n += r.run_id == run_.run_id ? 1 : 0;
  return n;
}

void Evolution::Record(const JobOutcome& outcome) {
  const InFlight flight = in_flight_.at(outcome.job.evaluation_id);
  const ga::Individual& individual = flight.individual;
  in_flight_.erase(outcome.job.evaluation_id);
  const auto& r = outcome.result;
  ga::EvaluationOutcome o;
  o.loop_closures = r.loop_closures;
  o.has_ground_truth = r.has_ground_truth;
  o.true_positives = r.true_positives;
  o.false_positives = r.false_positives;
  o.has_odometry_judgement = r.has_odometry_judgement;
  o.odometry_true_positives = r.odometry_true_positives;
  o.odometry_false_positives = r.odometry_false_positives;
  double fitness = 0;
  try {
    fitness = ga::Fitness(run_.config.fitness, o);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("evaluation " + outcome.job.evaluation_id + " on " + r.robot_id +
                             ": " + e.what());
  }
  const ga::Judged judged = ga::JudgedPositives(run_.config.fitness.judge, o);
  ga::EvaluationRecord record;
  record.run_id = run_.run_id;
  record.evaluation_id = outcome.job.evaluation_id;
  record.generation = individual.generation;
  record.index = individual.index;
  record.attempt = static_cast<int>(r.attempt);
  record.genome = ga::GenomeToString(individual.genome);
  record.prediction_lc = outcome.job.prediction_lc;
  record.parameters = outcome.job.parameters;
  record.fitness_kind = ga::FitnessName(run_.config.fitness.kind);
  record.fitness = fitness;
  record.loop_closures = o.loop_closures;
  record.has_ground_truth = o.has_ground_truth;
  record.true_positives = o.true_positives;
  record.false_positives = o.false_positives;
  record.frames_processed = r.frames_processed;
  record.robot_id = r.robot_id;
  record.episode_duration_s = r.episode_duration;
  record.wall_duration_s = r.wall_duration;
  record.episode = flight.episode;
  record.start_heading_deg =
      run_.config.evaluation.start_headings_deg.at(static_cast<size_t>(flight.episode));
  if (run_.config.fitness.kind == ga::FitnessKind::kPrecisionAware && judged.available) {
    record.judge = ga::JudgeName(judged.by);
  }
  record.revisit_frames = r.revisit_frames;
  record.has_odometry_judgement = o.has_odometry_judgement;
  record.odometry_true_positives = o.odometry_true_positives;
  record.odometry_false_positives = o.odometry_false_positives;
  for (const auto& l : r.closures) {
    record.closures.push_back({static_cast<int>(l.query), static_cast<int>(l.match),
                               static_cast<int>(l.inliers), l.judged ? int{l.correct} : -1,
                               l.odometry_judged ? int{l.odometry_correct} : -1});
  }
  // The candidate's fitness once its last episode is in: the mean over its episodes.
  const CandidateKey key{individual.generation, individual.index};
  std::map<int, double>& episodes = episode_fitness_[key];
  episodes[flight.episode] = fitness;
  const bool complete = episodes.size() == episodes_per_candidate();
  if (complete) {
    double sum = 0;
    for (const auto& [episode, f] : episodes) sum += f;
    record.candidate_fitness = sum / static_cast<double>(episodes.size());
  }
  // Log first, then tell and checkpoint: a crash in between is repaired on resume.
  log_->Append(record);
  records_.push_back(record);
  const int generation_before = engine_->generation();
  if (complete) {
    episode_fitness_.erase(key);
    engine_->Tell(individual.generation, individual.index, record.candidate_fitness);
  }
  const double elapsed = run_.elapsed_before_s + Seconds(Clock::now() - started_);
  ga::WriteFileAtomically((dir_ / "checkpoint.json").string(),
                          Checkpoint(run_, *engine_, elapsed, records_.size()).dump(1));
  PrintProgress(ProgressLine{individual.generation, run_.config.ga.generations, EpisodesLogged(),
                             ga::EpisodesTotal(run_.config), record,
                             engine_->Best() ? engine_->Best()->second : record.candidate_fitness,
                             elapsed});
  if (engine_->generation() != generation_before || engine_->Finished()) WriteSummaries();
  PublishProgress(false);
}

void Evolution::WriteSummaries() {
  std::vector<ga::GenerationRow> rows = GenerationRows(records_, run_.run_id, *engine_);
  ga::WriteFileAtomically((dir_ / "generations.csv").string(), ga::GenerationsCsv(rows));
  const std::string label = run_.config.fitness.kind == ga::FitnessKind::kLoopClosures
                                ? "Loop closures"
                                : "Precision-aware fitness";
  ga::PlotFitnessPerGeneration(rows, (dir_ / "fitness.png").string(), label);
  if (auto best = engine_->Best()) {
    const ga::BestResult result = BestOf(records_, run_.run_id, *best, layout_, run_.config);
    ga::WriteFileAtomically((dir_ / "best.json").string(), ga::BestJson(result));
    ga::WriteFileAtomically(
        (dir_ / "best_rtabmap.ini").string(),
        ga::BestRtabmapIni(result, "evoloop GA run " + run_.run_id + " (seed " +
                                       std::to_string(run_.config.ga.seed) + ")"));
    ga::PlotCurves(result.prediction_lc, ga::DefaultPredictionLc(), (dir_ / "curve.png").string());
  }
}

void Evolution::PublishProgress(bool finished) {
  evoloop_msgs::msg::GaProgress p;
  p.header().stamp(ToRosTime(WallNowNs()));
  p.run_id(run_.run_id);
  p.fitness(ga::FitnessName(run_.config.fitness.kind));
  p.generation(
      static_cast<uint32_t>(std::min(engine_->generation(), run_.config.ga.generations - 1)));
  p.generations(static_cast<uint32_t>(run_.config.ga.generations));
  p.evaluations_done(static_cast<uint32_t>(engine_->evaluations_done()));
  p.evaluations_total(static_cast<uint32_t>(engine_->evaluations_total()));
  p.evaluations_running(static_cast<uint32_t>(in_flight_.size()));
  if (auto best = engine_->Best()) {
    p.best_fitness(best->second);
    const ga::Decoded d = ga::Decode(layout_, best->first.genome);
    for (size_t i = 0; i < 18; ++i) p.best_prediction_lc()[i] = d.prediction_lc[i];
  }
  const double elapsed = run_.elapsed_before_s + Seconds(Clock::now() - started_);
  p.elapsed(elapsed);
  p.finished(finished);
  progress_->Write(p);
}

int Evolution::Run(ShutdownSignal& shutdown) {
  if (options_.resume) {
    Resume();
  } else {
    Start();
  }
  progress_ = std::make_unique<dds::Writer<evoloop_msgs::msg::GaProgressPubSubType>>(
      participant_, EVOLOOP_TOPIC_GA_PROGRESS, dds::QosPreset::kLatestState);
  DispatcherOptions d;
  d.run_id = run_.run_id;
  d.turns = run_.episode.turns;
  d.angular_speed = run_.episode.angular_speed_deg * M_PI / 180.0;
  d.timeout_s = run_.config.evaluation.timeout_s;
  d.max_attempts = run_.config.evaluation.max_attempts;
  for (const ga::EvaluationRecord& r : records_) {
    if (r.run_id == run_.run_id) d.logged.insert(r.evaluation_id);
  }
  WarnIfEpisodeOutlastsTimeout(run_.episode.turns, run_.episode.angular_speed_deg, d.timeout_s,
                               "evaluation.timeout_s");
  dispatcher_ = std::make_unique<Dispatcher>(participant_, d);
  if (!WaitForRobots(*dispatcher_, run_.episode.wait_for_robots_s, shutdown)) {
    if (!options_.resume) DiscardUnstartedRun();
    return 1;
  }
  spdlog::info(
      "run {} ({}): {} generations of {}, {} candidates x {} episodes, fitness {}, {} genes; "
      "output in {}",
      run_.run_id, run_.config.mode, run_.config.ga.generations, run_.config.ga.population,
      engine_->evaluations_total(), episodes_per_candidate(),
      ga::FitnessName(run_.config.fitness.kind), layout_.bits(), dir_.string());
  bool first = options_.resume;
  while (!engine_->Finished() && !shutdown.Requested()) {
    while (auto individual = engine_->Ask()) Submit(*individual, first);
    first = false;
    for (const JobOutcome& outcome : dispatcher_->Poll(std::chrono::milliseconds(100))) {
      if (!outcome.ok) {
        // Never a fitness of 0: the run stops here, resumable once the robot side is fixed.
        spdlog::error("evaluation {} {}; the run stops (resume it with --resume {})",
                      outcome.job.evaluation_id, outcome.failure, dir_.string());
        return 1;
      }
      Record(outcome);
    }
  }
  if (shutdown.Requested()) {
    spdlog::warn("interrupted: resume with --resume {}", dir_.string());
    return 130;
  }
  WriteSummaries();
  PublishProgress(true);
  const auto best = engine_->Best();
  std::printf("best fitness %g (%s), Bayes/PredictionLC %s\noutputs in %s\n", best->second,
              EvaluationId(best->first.generation, best->first.index).c_str(),
              ga::PredictionLcString(ga::Decode(layout_, best->first.genome).prediction_lc).c_str(),
              dir_.string().c_str());
  return 0;
}

}  // namespace

int RunEvolve(dds::Participant& participant, const EvolveOptions& options,
              ShutdownSignal& shutdown) {
  Evolution evolution(participant, options);
  return evolution.Run(shutdown);
}

}  // namespace evoloop
