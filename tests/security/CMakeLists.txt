# DDS-Security: the certificate tool, bad certificates, and a secure robot that refuses
# participants without the right certificate and permissions.
evoloop_add_process_test(NAME security_secure_robot SOURCES secure_robot_test.cc TIMEOUT 300
                         LIBS evoloop_dds)
evoloop_add_dds_test(NAME security_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_errors.sh
                     ${PROJECT_SOURCE_DIR})
