#ifndef EVOLOOP_PARTICIPANTS_BASE_MESSAGES_H_
#define EVOLOOP_PARTICIPANTS_BASE_MESSAGES_H_

#include "base/episode.h"
#include "evoloop_msgs.h"

namespace evoloop {

inline evoloop_msgs::msg::EpisodeState ToEpisodeState(base::EpisodePhase phase) {
  using evoloop_msgs::msg::EpisodeState;
  switch (phase) {
    case base::EpisodePhase::kIdle:
      return EpisodeState::EPISODE_IDLE;
    case base::EpisodePhase::kSettling:
    case base::EpisodePhase::kTurning:
      return EpisodeState::EPISODE_RUNNING;
    case base::EpisodePhase::kDone:
      return EpisodeState::EPISODE_DONE;
    case base::EpisodePhase::kAborted:
      return EpisodeState::EPISODE_ABORTED;
  }
  return EpisodeState::EPISODE_IDLE;
}

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_BASE_MESSAGES_H_
