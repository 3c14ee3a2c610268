# Every dependency comes from Debian 12 and is found here, once, by find_package.
# launch_scripts/setup installs the packages named in the messages below.

find_package(fastcdr 1.0 REQUIRED)            # libfastcdr-dev
find_package(fastrtps 2.9 REQUIRED)           # libfastrtps-dev (Fast DDS 2.9)
find_package(CycloneDDS 0.10 REQUIRED)        # cyclonedds-dev
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d flann)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)   # libeigen3-dev
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters registration)  # libpcl-dev
find_package(Ceres 2.1 REQUIRED)              # libceres-dev
find_package(CLI11 2 REQUIRED)                # libcli11-dev
find_package(yaml-cpp 0.7 REQUIRED)           # libyaml-cpp-dev
find_package(nlohmann_json 3 REQUIRED)        # nlohmann-json3-dev
find_package(spdlog 1.10 REQUIRED)            # libspdlog-dev
find_package(SQLite3 REQUIRED)                # libsqlite3-dev
find_package(OpenSSL 3 REQUIRED)              # libssl-dev: checks DDS-Security files
find_package(Threads REQUIRED)

find_program(FASTDDSGEN_EXECUTABLE fastddsgen)  # fastddsgen (Java)
if(NOT FASTDDSGEN_EXECUTABLE)
  message(FATAL_ERROR "fastddsgen not found: install the Debian package 'fastddsgen'")
endif()
find_program(IDLC_EXECUTABLE idlc)              # cyclonedds-tools
if(NOT IDLC_EXECUTABLE)
  message(FATAL_ERROR "idlc not found: install the Debian package 'cyclonedds-tools'")
endif()

if(EVOLOOP_BUILD_TESTS)
  find_package(GTest REQUIRED)                # libgtest-dev, libgmock-dev
endif()
if(EVOLOOP_BUILD_BENCH)
  find_package(benchmark REQUIRED)            # libbenchmark-dev
endif()
