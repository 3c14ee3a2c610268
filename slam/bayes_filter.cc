#include "slam/bayes_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evoloop::slam {

BayesFilterOptions BayesFilterOptionsFrom(const Parameters& parameters) {
  BayesFilterOptions options;
  options.prediction_lc = parameters.bayes.prediction_lc;
  options.virtual_place_prior = parameters.bayes.virtual_place_prior_thr;
  options.uniform_first_posterior = parameters.evoloop.uniform_first_posterior;
  return options;
}

BayesFilter::BayesFilter(const BayesFilterOptions& options)
    : model_(options.prediction_lc, options.virtual_place_prior),
      uniform_first_posterior_(options.uniform_first_posterior) {}

const std::map<int, double>& BayesFilter::Update(const std::map<int, double>& likelihood,
                                                 const NodeGraph& graph) {
  if (likelihood.empty() || likelihood.begin()->first != kVirtualPlaceId) {
    throw std::invalid_argument("Bayes filter: the likelihood has no virtual place (-1)");
  }
  ids_.clear();
  for (const auto& [id, value] : likelihood) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument("Bayes filter: likelihood of " + std::to_string(id) + " is " +
                                  std::to_string(value));
    }
    ids_.push_back(id);
  }
  transition_.Build(model_, ids_, graph, &search_);

  // The previous posterior on the current states: kept, 0 for a new place, and on the very
  // first update RTAB-Map's 1 everywhere (or certainty of the virtual place).
  previous_.assign(ids_.size(), 0.0);
  if (posterior_.empty()) {
    if (uniform_first_posterior_) {
      previous_.assign(ids_.size(), 1.0);
    } else {
      previous_[0] = 1.0;
    }
  } else {
    auto it = posterior_.begin();
    for (size_t k = 0; k < ids_.size(); ++k) {
      while (it != posterior_.end() && it->first < ids_[k]) ++it;
      if (it != posterior_.end() && it->first == ids_[k]) previous_[k] = it->second;
    }
  }
  transition_.Multiply(previous_, &prior_);

  double sum = 0.0;
  size_t k = 0;
  for (const auto& [id, value] : likelihood) {
    prior_[k] *= value;
    sum += prior_[k++];
  }
  if (sum != 0.0) {
    for (double& p : prior_) p /= sum;
  }
  posterior_.clear();
  for (k = 0; k < ids_.size(); ++k) posterior_.emplace_hint(posterior_.end(), ids_[k], prior_[k]);
  return posterior_;
}

double HypothesisValue(const std::map<int, double>& posterior) {
  if (posterior.empty()) return 0.0;
  const auto it = posterior.find(kVirtualPlaceId);
  return 1.0 - (it == posterior.end() ? 0.0 : it->second);
}

int HighestHypothesisId(const std::map<int, double>& posterior) {
  int best_id = 0;
  double best = 0.0;
  // From the newest down with a strict '>': ties go to the more recent place.
  for (auto it = posterior.rbegin(); it != posterior.rend() && it->first > 0; ++it) {
    if (it->second > best) {
      best = it->second;
      best_id = it->first;
    }
  }
  return best_id;
}

}  // namespace evoloop::slam
