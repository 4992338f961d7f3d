# tofguard_fastdds_peer: the interop peer of tofguard's ROS 2 I/O, on eProsima Fast DDS (an
# independent DDS implementation; tofguard itself speaks Cyclone DDS). Its message types are
# written by hand with Fast CDR (ros2_types.*), there being no fastddsgen on the build machines.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(tofguard_fastdds_peer fastdds_peer.cpp ros2_types.cpp)
target_link_libraries(tofguard_fastdds_peer PRIVATE tofguard_robot fastrtps fastcdr CLI11::CLI11
                      nlohmann_json::nlohmann_json)
