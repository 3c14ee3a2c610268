# Latency on a link where the kernel has no netem: packets queued by nftables (NFQUEUE) are
# held and let through later (tests only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(evoloop-netdelay netdelay.cc)
target_link_libraries(evoloop-netdelay PRIVATE PkgConfig::NETFILTER_QUEUE CLI11::CLI11
                      evoloop_warnings)

# The robot and the workstation on two hosts made of network namespaces joined by a veth pair:
# a clean link, a lossy, slow link cut mid-run, and a SLAM killed mid-episode (needs root).
evoloop_add_dds_test(NAME ga_two_hosts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ga_two_hosts.sh
                     TIMEOUT 900)
# The clean run again with DDS-Security on every participant (docs/security.md).
evoloop_add_dds_test(NAME security_ga_two_hosts
                     COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ga_two_hosts.sh --secure ${PROJECT_SOURCE_DIR}
                     TIMEOUT 600)
# The clean run again with discovery by unicast peers only (no multicast crosses the link).
evoloop_add_dds_test(NAME ga_two_hosts_unicast
                     COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ga_two_hosts.sh --unicast ${PROJECT_SOURCE_DIR}
                     TIMEOUT 600)
