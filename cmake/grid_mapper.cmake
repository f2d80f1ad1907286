# The grid robot's front end: MRPT ICP occupancy-grid SLAM + the WiFi log, the ROS
# node/nodelet around them, and the `wmm slam` offline command. See docs/grid_mapper.md.
find_package(mrpt-slam REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-obs REQUIRED)
find_package(mrpt-ros1bridge REQUIRED)

# ROS-free and MRPT-free: the scan checks and the WiFi log (also wifi_logger's, see
# cmake/wifi_logger.cmake).
add_library(wmm_wifi_log
  src/grid_mapper/scan_checks.cpp
  src/grid_mapper/wifi_log.cpp)
target_include_directories(wmm_wifi_log PUBLIC include)
target_link_libraries(wmm_wifi_log PUBLIC wmm_core)
set_target_properties(wmm_wifi_log PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS-free: the SLAM core and the grid refinement of alignments (MRPT).
add_library(wmm_grid_mapper_core src/grid_mapper/grid_mapper.cpp src/grid_mapper/grid_refinement.cpp)
target_include_directories(wmm_grid_mapper_core PUBLIC include)
target_link_libraries(wmm_grid_mapper_core PUBLIC wmm_wifi_log mrpt::slam mrpt::maps mrpt::obs)
set_target_properties(wmm_grid_mapper_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS messages, no MRPT: WiFi maps and occupancy grids to and from the ROS-free types.
add_library(wmm_wifi_msgs src/grid_mapper/wifi_msgs.cpp src/grid_mapper/wifi_map_publisher.cpp)
target_include_directories(wmm_wifi_msgs PUBLIC include)
target_include_directories(wmm_wifi_msgs SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wmm_wifi_msgs PUBLIC wmm_wifi_log ${catkin_LIBRARIES})
add_dependencies(wmm_wifi_msgs ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(wmm_wifi_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS-aware: conversions, map files, the message pipeline shared by the node and `wmm slam`,
# and the glue class.
add_library(wmm_grid_mapper
  src/grid_mapper/conversions.cpp
  src/grid_mapper/map_files.cpp
  src/grid_mapper/pipeline.cpp
  src/grid_mapper/grid_mapper_ros.cpp
  src/grid_mapper/grid_mapper_diagnostics.cpp)
target_include_directories(wmm_grid_mapper PUBLIC include)
target_include_directories(wmm_grid_mapper SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wmm_grid_mapper PUBLIC wmm_grid_mapper_core wmm_wifi_msgs mrpt::ros1bridge ${catkin_LIBRARIES})
add_dependencies(wmm_grid_mapper ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(wmm_grid_mapper PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(grid_mapper src/grid_mapper/grid_mapper_node.cpp)
target_link_libraries(grid_mapper wmm_grid_mapper)

add_library(wmm_grid_mapper_nodelet src/grid_mapper/grid_mapper_nodelet.cpp)
target_link_libraries(wmm_grid_mapper_nodelet wmm_grid_mapper)

# `wmm slam` lives in src/tools/cmd_slam.cpp (globbed into wmm by the root CMakeLists).
target_link_libraries(wmm wmm_grid_mapper)
add_dependencies(wmm ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS wmm_wifi_log wmm_grid_mapper_core wmm_wifi_msgs wmm_grid_mapper wmm_grid_mapper_nodelet grid_mapper
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/wifi_scanner)
  catkin_install_python(PROGRAMS scripts/wifi_scanner DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING)
  # Writes the synthetic bag of test/data/grid_mapper/ (see test/grid_mapper/make_test_bag.cpp).
  add_executable(wmm_grid_mapper_make_bag test/grid_mapper/make_test_bag.cpp)
  target_link_libraries(wmm_grid_mapper_make_bag wmm_grid_mapper)

  catkin_add_gtest(wmm_grid_mapper_test test/test_main.cpp
    test/grid_mapper/test_pose_interpolation.cpp
    test/grid_mapper/test_grid_refinement.cpp
    test/grid_mapper/test_scan_checks.cpp
    test/grid_mapper/test_map_files.cpp
    test/grid_mapper/test_wifi_map_publisher.cpp
    test/grid_mapper/test_pipeline.cpp
    test/grid_mapper/test_slam_command.cpp
    test/grid_mapper/test_grid_mapper_diagnostics.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wmm_grid_mapper_test wmm_grid_mapper)
  target_compile_definitions(wmm_grid_mapper_test PRIVATE
    WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
  add_dependencies(wmm_grid_mapper_test wmm)

  find_package(rostest REQUIRED)
  add_executable(wmm_grid_mapper_rostest test/test_main.cpp test/grid_mapper/rostest_grid_mapper.cpp)
  target_link_libraries(wmm_grid_mapper_rostest wmm_grid_mapper ${GTEST_LIBRARIES})
  target_include_directories(wmm_grid_mapper_rostest SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
  # The rostest also runs `wmm slam` on the bag to compare offline with live.
  target_compile_definitions(wmm_grid_mapper_rostest PRIVATE WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
  add_dependencies(wmm_grid_mapper_rostest wmm grid_mapper)
  add_rostest(test/grid_mapper/grid_mapper.test DEPENDENCIES wmm_grid_mapper_rostest grid_mapper wmm)
endif()
target_compile_definitions(wmm PRIVATE
  WMM_GRID_MAPPER_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/grid_mapper.ini")
