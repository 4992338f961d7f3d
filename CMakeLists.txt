cmake_minimum_required(VERSION 3.25)
project(tofguard LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TOFGUARD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TOFGUARD_BUILD_BENCH "Build the Google Benchmark kernels" ON)
option(TOFGUARD_BUILD_FUZZ "Build the libFuzzer targets (clang; tests/fuzz/run.sh)" OFF)
# Off: the headless robot binary, configured and built without Dear ImGui, GLFW, EGL or X11.
option(TOFGUARD_MONITOR "Build the operator monitor (Dear ImGui, GLFW, EGL) into tofguard" ON)
# On: the ROS 2 sensors and outputs over DDS (hw/ros2/, Cyclone DDS) and the Fast DDS interop test.
option(TOFGUARD_ROS2 "Build the ROS 2 I/O over Cyclone DDS (hw/ros2)" ON)
set(TOFGUARD_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")

add_compile_options(-Wall -Wextra)
if(TOFGUARD_SANITIZE)
  add_compile_options(-fsanitize=${TOFGUARD_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${TOFGUARD_SANITIZE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

# The embedded default robot and scene: `tofguard run` with no files runs on these.
function(tofguard_embed out_var name file)
  file(READ "${file}" content)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
  set(${out_var} "inline constexpr const char* ${name} = R\"tofguard_embed(${content})tofguard_embed\";\n" PARENT_SCOPE)
endfunction()
tofguard_embed(embed_robot kDefaultRobotYaml "${CMAKE_SOURCE_DIR}/config/robots/default.yaml")
tofguard_embed(embed_scene kDefaultSceneYaml "${CMAKE_SOURCE_DIR}/config/scenes/default.yaml")
tofguard_embed(embed_drive kDriveYaml "${CMAKE_SOURCE_DIR}/config/drive.yaml")
# The presets (config/presets/NAME.yaml), selectable by NAME wherever the binary runs.
file(GLOB preset_files CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/config/presets/*.yaml")
set(embed_presets "struct EmbeddedFile {\n  const char* name;\n  const char* text;\n};\ninline constexpr EmbeddedFile kEmbeddedPresets[] = {\n")
foreach(preset_file ${preset_files})
  get_filename_component(preset_name "${preset_file}" NAME_WE)
  file(READ "${preset_file}" preset_content)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${preset_file}")
  string(APPEND embed_presets "    {\"${preset_name}\", R\"tofguard_embed(${preset_content})tofguard_embed\"},\n")
endforeach()
string(APPEND embed_presets "};\n")
file(CONFIGURE OUTPUT "${CMAKE_BINARY_DIR}/generated/robot/embedded_config.h"
     CONTENT "// Generated from config/ by CMake. Do not edit.\n#pragma once\nnamespace tofguard::robot {\n${embed_robot}${embed_scene}${embed_drive}${embed_presets}}  // namespace tofguard::robot\n")

# The layers, each folder one target, each including only the folders below it
# (scripts/check_layers.sh): core <- nodes, hw <- engine <- robot <- monitor <- app (the CLI).
# core/: data types, robot model, stats and strict YAML reading, the vocabulary every layer shares.
file(GLOB core_sources CONFIGURE_DEPENDS core/*.cpp)
add_library(tofguard_core STATIC ${core_sources})
target_include_directories(tofguard_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tofguard>)
target_link_libraries(tofguard_core PUBLIC Eigen3::Eigen opencv_core opencv_calib3d yaml-cpp)

# nodes/: the perception steps. hw/: the sensor interfaces, the simulator and the recording format.
file(GLOB nodes_sources CONFIGURE_DEPENDS nodes/*.cpp)
add_library(tofguard_nodes STATIC ${nodes_sources})
target_link_libraries(tofguard_nodes PUBLIC tofguard_core opencv_imgproc)

# planner/: the closed-loop drive's local planner, on the virtual scan and odometry alone.
file(GLOB planner_sources CONFIGURE_DEPENDS planner/*.cpp)
add_library(tofguard_planner STATIC ${planner_sources})
target_link_libraries(tofguard_planner PUBLIC tofguard_core)

file(GLOB hw_sources CONFIGURE_DEPENDS hw/*.cpp)
add_library(tofguard_hw STATIC ${hw_sources})
target_link_libraries(tofguard_hw PUBLIC tofguard_core opencv_imgcodecs)

# hw/ros2/: ROS 2 sensors and publishers over DDS, spoken directly through Cyclone DDS's C API
# with ROS 2's topic and type names (ros2_messages.idl, compiled by idlc as final/XCDR1).
if(TOFGUARD_ROS2)
  enable_language(C)  # idlc writes C
  find_package(CycloneDDS REQUIRED)
  idlc_generate(TARGET tofguard_ros2_messages FILES hw/ros2/ros2_messages.idl
                DEFAULT_EXTENSIBILITY final)
  # The generated types are compiled into tofguard_ros2 and stay private to its sources.
  get_target_property(ros2_message_sources tofguard_ros2_messages INTERFACE_SOURCES)
  get_target_property(ros2_message_dir tofguard_ros2_messages INTERFACE_INCLUDE_DIRECTORIES)
  file(GLOB ros2_sources CONFIGURE_DEPENDS hw/ros2/*.cpp)
  add_library(tofguard_ros2 STATIC ${ros2_sources} ${ros2_message_sources})
  target_include_directories(tofguard_ros2 PRIVATE ${ros2_message_dir})
  target_link_libraries(tofguard_ros2 PUBLIC tofguard_hw CycloneDDS::ddsc)
endif()

# engine/: the flow graph and its options.
file(GLOB engine_sources CONFIGURE_DEPENDS engine/*.cpp)
add_library(tofguard_engine STATIC ${engine_sources})
target_link_libraries(tofguard_engine PUBLIC tofguard_nodes tofguard_hw PRIVATE TBB::tbb)

# robot/: the composition: config files and presets, floor-model files, the simulated robot,
# recording writer and reader, the sinks.
file(GLOB robot_sources CONFIGURE_DEPENDS robot/*.cpp)
if(NOT TOFGUARD_ROS2)
  list(FILTER robot_sources EXCLUDE REGEX "/ros2_[a-z_]+\\.cpp$")
endif()
add_library(tofguard_robot STATIC ${robot_sources})
target_include_directories(tofguard_robot PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tofguard_robot PUBLIC tofguard_engine tofguard_planner)
if(TOFGUARD_ROS2)
  target_link_libraries(tofguard_robot PUBLIC tofguard_ros2)
  target_compile_definitions(tofguard_robot PUBLIC TOFGUARD_ROS2=1)
endif()

# The operator monitor: Dear ImGui (Debian ships only a pkg-config file, and its static library
# needs stb for the font atlas), GLFW for the window, EGL for off-screen snapshots.
if(TOFGUARD_MONITOR)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  find_package(glfw3 REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(PNG REQUIRED)  # a snapshot's text chunks (monitor/png_file.h)
  file(GLOB monitor_sources CONFIGURE_DEPENDS monitor/*.cpp)
  add_library(tofguard_monitor STATIC ${monitor_sources})
  target_link_libraries(tofguard_monitor PUBLIC tofguard_robot PkgConfig::IMGUI glfw
                        OpenGL::OpenGL OpenGL::EGL PNG::PNG ${CMAKE_DL_LIBS})
endif()

# app/: the command line. Its verbs are a library for the tests; the executable adds main, the
# allocation counter (executables only) and, with the monitor, the monitor's verbs.
file(GLOB app_sources CONFIGURE_DEPENDS app/*.cpp)
list(FILTER app_sources EXCLUDE REGEX "/(main|alloc_hook|monitor_commands)\\.cpp$")
add_library(tofguard_app STATIC ${app_sources})
target_link_libraries(tofguard_app PUBLIC tofguard_robot nlohmann_json::nlohmann_json
                      CLI11::CLI11)
# `tofguard --version`: the project's version, the commit (git describe, at every build) and the
# build type, in generated/app/build_info.h.
set(build_info_header ${CMAKE_BINARY_DIR}/generated/app/build_info.h)
add_custom_target(tofguard_build_info
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${build_info_header}
                          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                          -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${build_info_header}
                  COMMENT "" VERBATIM)
add_dependencies(tofguard_app tofguard_build_info)
target_include_directories(tofguard_app PRIVATE ${CMAKE_BINARY_DIR}/generated)

add_executable(tofguard app/main.cpp app/alloc_hook.cpp)
target_link_libraries(tofguard PRIVATE tofguard_app TBB::tbb)
if(TOFGUARD_MONITOR)
  target_sources(tofguard PRIVATE app/monitor_commands.cpp)
  target_link_libraries(tofguard PRIVATE tofguard_monitor)
  target_compile_definitions(tofguard PRIVATE TOFGUARD_MONITOR=1)
else()
  target_compile_definitions(tofguard PRIVATE TOFGUARD_MONITOR=0)
endif()

# The libraries as a package: headers under include/tofguard/<folder>/ (included as
# "engine/engine.h"), the targets as tofguard::core ... tofguard::robot, found with
# find_package(tofguard) (examples/embed/).
set(tofguard_libraries core nodes hw planner engine robot)
if(TOFGUARD_ROS2)
  list(APPEND tofguard_libraries ros2)
  file(GLOB ros2_headers CONFIGURE_DEPENDS hw/ros2/*.h)
  install(FILES ${ros2_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tofguard/hw/ros2)
endif()
foreach(layer ${tofguard_libraries})
  set_target_properties(tofguard_${layer} PROPERTIES EXPORT_NAME ${layer})
  file(GLOB layer_headers CONFIGURE_DEPENDS ${layer}/*.h)
  install(FILES ${layer_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tofguard/${layer})
  install(TARGETS tofguard_${layer} EXPORT tofguardTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
set(tofguard_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/tofguard)
install(EXPORT tofguardTargets NAMESPACE tofguard:: DESTINATION ${tofguard_cmake_dir})
configure_package_config_file(cmake/tofguardConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/tofguardConfig.cmake
                              INSTALL_DESTINATION ${tofguard_cmake_dir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tofguardConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tofguardConfig.cmake ${CMAKE_BINARY_DIR}/tofguardConfigVersion.cmake
        DESTINATION ${tofguard_cmake_dir})
install(TARGETS tofguard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The shipped robots, scenes, courses and presets, where an installed tofguard looks for them
# (<prefix>/bin/../share/tofguard/config, app/shipped_config.h).
install(DIRECTORY config/ DESTINATION share/tofguard/config)

if(TOFGUARD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test binary per layer, linked against that layer only.
  foreach(area core nodes hw planner engine robot monitor app)
    file(GLOB test_sources CONFIGURE_DEPENDS tests/${area}/*_test.cpp)
    if(test_sources AND TARGET tofguard_${area})
      add_executable(tests_${area} ${test_sources})
      # The engine's tests build their robots through robot/ (configs, the simulator).
      set(test_lib tofguard_${area})
      if(area STREQUAL "engine")
        set(test_lib tofguard_robot)
      endif()
      target_link_libraries(tests_${area} PRIVATE ${test_lib} GTest::gtest_main GTest::gmock)
      target_include_directories(tests_${area} PRIVATE ${CMAKE_BINARY_DIR}/generated)
      target_compile_definitions(tests_${area} PRIVATE TOFGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
      # Labelled by layer, so that a sanitizer run can pick its binaries (ctest -L).
      set(test_properties PROPERTIES LABELS ${area})
      if(TOFGUARD_SANITIZE AND area STREQUAL "monitor")
        # Mesa's OpenGL driver leaves blocks referenced only from its own globals, which
        # eglTerminate and glfwTerminate unload, so LeakSanitizer reports them at exit.
        list(APPEND test_properties ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
      endif()
      gtest_discover_tests(tests_${area} DISCOVERY_TIMEOUT 60 ${test_properties})
    endif()
  endforeach()
  if(TOFGUARD_SANITIZE MATCHES "thread")
    # A deliberate race that scripts/tsan.sh requires ThreadSanitizer to report.
    add_executable(tsan_canary tests/sanitizers/tsan_canary.cpp)
    target_link_libraries(tsan_canary PRIVATE tofguard_robot)
  endif()
  foreach(area app monitor)
    if(TARGET tests_${area})
      target_compile_definitions(tests_${area} PRIVATE TOFGUARD_BINARY="$<TARGET_FILE:tofguard>"
                                 TOFGUARD_PROJECT_VERSION="${PROJECT_VERSION}")
      add_dependencies(tests_${area} tofguard)
    endif()
  endforeach()
endif()

if(TOFGUARD_ROS2 AND TOFGUARD_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/ros2/fastdds_peer/CMakeLists.txt)
  # The interop peer: a ROS 2-style node on eProsima Fast DDS, an independent DDS implementation.
  add_subdirectory(tests/ros2/fastdds_peer)
  # The bus tests: tofguard processes and the peer on loopback.
  file(GLOB ros2_test_sources CONFIGURE_DEPENDS tests/ros2/*_test.cpp)
  add_executable(tests_ros2 ${ros2_test_sources})
  target_link_libraries(tests_ros2 PRIVATE tofguard_robot GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(tests_ros2 PRIVATE TOFGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             TOFGUARD_BINARY="$<TARGET_FILE:tofguard>"
                             TOFGUARD_PEER="$<TARGET_FILE:tofguard_fastdds_peer>")
  add_dependencies(tests_ros2 tofguard tofguard_fastdds_peer)
  if(TOFGUARD_SANITIZE)
    target_compile_definitions(tests_ros2 PRIVATE TOFGUARD_SANITIZED=1)  # slower processes
  endif()
  gtest_discover_tests(tests_ros2 DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros2)
endif()

if(TOFGUARD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS bench/*_bench.cpp)
  if(bench_sources)
    add_executable(tofguard_kernels_bench ${bench_sources} app/alloc_hook.cpp)
    target_link_libraries(tofguard_kernels_bench PRIVATE tofguard_robot benchmark::benchmark_main)
    target_compile_definitions(tofguard_kernels_bench PRIVATE
                               TOFGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endif()

if(TOFGUARD_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
