// evoloop-base: the robot's base controller. Turns rt/cmd_vel and episode commands into motion,
// publishes rt/odom (50 Hz), the true pose on rt/sim/ground_truth (simulator) and episode
// status; stops on watchdog timeout, e-stop, or loss of the commanding participant.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <memory>

#include "base/sim_backend.h"
#include "participants/base/base_node.h"
#include "participants/base/config.h"
#include "participants/common/cli.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"
#include "participants/common/shutdown.h"

int main(int argc, char** argv) {
  evoloop::ShutdownSignal shutdown;  // first, before any thread exists
  CLI::App app{"Base controller: cmd_vel and episodes in, odometry and episode status out",
               "evoloop-base"};
  evoloop::dds::DdsFlags dds_flags;
  std::string log_level = "info";
  std::string backend = "sim";
  std::string config_file;
  std::string time = "wall";
  evoloop::BaseNodeOptions node_options;
  std::optional<uint64_t> seed;
  evoloop::dds::AddDdsFlags(app, dds_flags);
  evoloop::AddLoggingFlags(app, log_level);
  app.add_option("--backend", backend, "drive: sim (kobuki: a later release)")
      ->check(CLI::IsMember({"sim"}));
  app.add_option("--robot-id", node_options.robot_id, "this robot's id in episode commands");
  app.add_option("--config", config_file,
                 "YAML: limits, command_timeout, sim start and odometry noise");
  app.add_option("--time", time, "wall: 50 Hz loop on the wall clock; sim: follow rt/clock")
      ->check(CLI::IsMember({"wall", "sim"}));
  app.add_option("--seed", seed, "odometry noise seed (overrides the config)");

  return evoloop::RunMain(app, argc, argv, [&] {
    evoloop::SetUpLogging("base", log_level);
    evoloop::BaseConfig config;
    if (!config_file.empty()) config = evoloop::LoadBaseConfig(config_file);
    if (seed) config.sim.seed = *seed;
    evoloop::ValidateBaseConfig(config);
    node_options.simulated_time = time == "sim";
    const auto dds_options = evoloop::dds::ResolveParticipantOptions(dds_flags, "evoloop-base");
    evoloop::dds::Participant participant(dds_options);
    auto controller = std::make_unique<evoloop::base::BaseController>(
        std::make_unique<evoloop::base::SimBackend>(config.sim), config.controller);
    evoloop::BaseNode node(participant, std::move(controller), node_options);
    spdlog::info("robot '{}' ready ({} backend, {} time, domain {})", node_options.robot_id,
                 backend, time, dds_options.domain_id);
    node.Spin(shutdown);
    spdlog::info("shutting down");
    return 0;
  });
}
