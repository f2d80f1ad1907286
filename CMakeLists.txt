cmake_minimum_required(VERSION 3.16)
project(wifi_map_merge)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# CI builds with -DWMM_WERROR=ON (.ci/run): a warning in the package's own code fails it.
option(WMM_WERROR "treat the package's warnings as errors" OFF)
if(WMM_WERROR)
  add_compile_options(-Werror)
endif()

set(WMM_CATKIN_COMPONENTS
  roscpp rospy std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs
  diagnostic_msgs diagnostic_updater dynamic_reconfigure tf2 tf2_msgs tf2_ros tf2_geometry_msgs
  nodelet pluginlib rosbag cv_bridge)
find_package(catkin REQUIRED COMPONENTS ${WMM_CATKIN_COMPONENTS} message_generation)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ml features2d flann calib3d)
find_package(Eigen3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)  # Debian libcli11-dev, header-only

# python/: wifi_scanner, wmm_lcm, wmm_maps (setup.py), before the messages' Python module.
catkin_python_setup()

add_message_files(FILES WifiAccessPoint.msg WifiScan.msg LocatedWifiScan.msg WifiMap.msg WifiMapUpdate.msg
  VertexPlacements.msg VertexPose.msg)
add_service_files(FILES SaveMap.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# The merger's runtime knobs (docs/merger.md): wifi_map_merge/MergerConfig.h and the Python
# wifi_map_merge.cfg module; before catkin_package(), as dynamic_reconfigure requires.
generate_dynamic_reconfigure_options(cfg/Merger.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wmm_core
  CATKIN_DEPENDS ${WMM_CATKIN_COMPONENTS} message_runtime)

# ---------------------------------------------------------------------------
# The merging engine: no ROS header, no ROS library (see include/wifi_map_merge/core).
file(GLOB WMM_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(wmm_core ${WMM_CORE_SOURCES})
target_include_directories(wmm_core PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_include_directories(wmm_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Only the OpenCV modules the engine uses: imgcodecs alone would load ~120 more shared
# libraries (GDAL, GDCM, ...) into every engine process, costing more than a merge.
target_link_libraries(wmm_core PUBLIC opencv_core opencv_imgproc opencv_ml)
set_target_properties(wmm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command line of the offline tool (tools/command.h over CLI11, which only
# command_line.cpp includes) and the engine's and the grid alignment's options on it.
add_library(wmm_cli STATIC src/tools/command_line.cpp src/tools/option_arguments.cpp
  src/tools/engine_options.cpp src/tools/alignment_arguments.cpp src/tools/progress_bar.cpp)
target_link_libraries(wmm_cli PUBLIC wmm_core PRIVATE CLI11::CLI11)
set_target_properties(wmm_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The offline command behind scripts/wmm: the engine's commands here, each component's
# commands (src/tools/cmd_*.cpp, listed below) only when that component is built.
add_library(wmm_engine_commands OBJECT src/tools/wmm_main.cpp src/tools/cmd_options.cpp
  src/tools/cmd_merge.cpp src/tools/cmd_align.cpp src/tools/cmd_tune.cpp src/tools/cmd_bench.cpp)
target_link_libraries(wmm_engine_commands PUBLIC wmm_cli)
target_compile_definitions(wmm_engine_commands PRIVATE WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# The image-feature baseline of `wmm align --method features` (feature_alignment.cpp), in `wmm`
# only: OpenCV's features2d and calib3d take 3 ms of every engine process's start.
set(WMM_FEATURE_BASELINE_LIBS opencv_features2d opencv_calib3d)
add_executable(wmm $<TARGET_OBJECTS:wmm_engine_commands> src/tools/feature_alignment.cpp
  src/tools/feature_alignment_tool.cpp)
target_link_libraries(wmm wmm_cli ${WMM_FEATURE_BASELINE_LIBS})
target_compile_definitions(wmm PRIVATE WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# The engine's commands alone (merge, eval, tune, tile, incremental), which scripts/wmm runs:
# without the components' libraries (MRPT, ROS, rosbag, LCM) the process starts in
# milliseconds instead of ~0.3 s.
add_executable(wmm_engine $<TARGET_OBJECTS:wmm_engine_commands>)
target_link_libraries(wmm_engine wmm_cli)

# ---------------------------------------------------------------------------
# Components around the engine; each owns one fragment under cmake/.
# Every component by default; the cache holds only a user's choice, so that components added to
# the tree later are built by existing workspaces too.
set(WMM_ALL_COMPONENTS "sim;lcm;grid_mapper;wifi_logger;appearance;merger")
set(WMM_COMPONENTS "" CACHE STRING
  "components around the engine to build (cmake/<component>.cmake); empty: all")
if(WMM_COMPONENTS STREQUAL "" OR WMM_COMPONENTS STREQUAL "sim;lcm;grid_mapper;appearance;merger")
  set(WMM_BUILT_COMPONENTS ${WMM_ALL_COMPONENTS})
else()
  set(WMM_BUILT_COMPONENTS ${WMM_COMPONENTS})
endif()
set(WMM_TOOLS_sim cmd_gen.cpp cmd_realdata.cpp cmd_simulate.cpp cmd_fig3.cpp)
set(WMM_TOOLS_grid_mapper cmd_slam.cpp grid_refinement_tool.cpp)
set(WMM_TOOLS_appearance cmd_appearance.cpp)
foreach(component ${WMM_BUILT_COMPONENTS})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/${component}.cmake)
    message(STATUS "wifi_map_merge: component ${component} is not in this tree")
    continue()
  endif()
  include(cmake/${component}.cmake)
  foreach(tool ${WMM_TOOLS_${component}})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/${tool})
      target_sources(wmm PRIVATE src/tools/${tool})
    endif()
  endforeach()
endforeach()

# The launch files' checks and rostest, for the components built above.
include(cmake/launch.cmake)

# ---------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  file(GLOB WMM_CORE_TESTS CONFIGURE_DEPENDS test/core/*.cpp)
  catkin_add_gtest(wmm_core_test test/test_main.cpp ${WMM_CORE_TESTS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wmm_core_test wmm_cli ${WMM_FEATURE_BASELINE_LIBS})
  # The grid-image baseline of the alignment benchmark lives with the tools.
  target_sources(wmm_core_test PRIVATE src/tools/feature_alignment.cpp)
  target_compile_definitions(wmm_core_test PRIVATE
    WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
  add_dependencies(wmm_core_test wmm)
  # The command line (CLI11 behind tools/command.h), the engine's and the alignment's schemas.
  catkin_add_gtest(wmm_tools_test test/test_main.cpp test/tools/test_command_line.cpp
    test/tools/test_engine_option_schema.cpp test/tools/test_alignment_option_schema.cpp
    test/tools/test_progress_bar.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wmm_tools_test wmm_cli)
  target_compile_definitions(wmm_tools_test PRIVATE WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # End to end on the world generator's worlds, when the simulated team is built.
  if(TARGET wmm_sim)
    target_sources(wmm_core_test PRIVATE test/core/end_to_end/test_generated_world.cpp)
  endif()
endif()

install(TARGETS wmm_core wmm wmm_engine
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/wifi_map_merge/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch_xml config maps DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The Python tools; their modules come from catkin_python_setup() above.
catkin_install_python(PROGRAMS scripts/wmm_lcm_send_dataset scripts/wmm_lcm_listen
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
