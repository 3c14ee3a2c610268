# The robot and the workstation on two hosts made of network namespaces joined by a veth pair:
# a clean link, a lossy link cut mid-run, and a SLAM killed mid-episode (needs root).
evoloop_add_dds_test(NAME ga_two_hosts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ga_two_hosts.sh
                     TIMEOUT 900)
# The clean run again with DDS-Security on every participant (docs/security.md).
evoloop_add_dds_test(NAME security_ga_two_hosts
                     COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ga_two_hosts.sh --secure ${PROJECT_SOURCE_DIR}
                     TIMEOUT 600)
