# evoloop-ga as a separate process over DDS: against a scripted robot (protocol faults), the
# robot's side of the protocol in evoloop-slam, and the simulated robot in lockstep (a whole
# run, resume after a kill, validation).
evoloop_add_process_test(NAME ga_coordinator SOURCES coordinator_test.cc TIMEOUT 300
                         LIBS evoloop_dds evoloop_ga_report spdlog::spdlog)
evoloop_add_process_test(NAME ga_robot_evaluation SOURCES robot_evaluation_test.cc TIMEOUT 300
                         LIBS evoloop_dds)
evoloop_add_process_test(NAME ga_run SOURCES ga_run_test.cc TIMEOUT 600
                         LIBS evoloop_ga_report spdlog::spdlog nlohmann_json::nlohmann_json)
