# The merger (docs/merger.md): the live engine, journal and map outputs (ROS-free
# library wmm_merger), the ROS glue (wmm_merger_ros), merger_node, the MergerNodelet, the
# latency bench and the tests. Needs the lcm component for the camera robots' link.
if(NOT TARGET wmm_lcm)
  message(WARNING "merger skipped: it needs the lcm component (WMM_COMPONENTS must list lcm before merger)")
  return()
endif()

find_package(Threads REQUIRED)
add_library(wmm_merger src/merger/journal.cpp src/merger/journal_writer.cpp
  src/merger/live_merger.cpp src/merger/live_merger_prepare.cpp
  src/merger/live_merger_training.cpp src/merger/map_output.cpp
  src/merger/fleet_alignment.cpp src/merger/grid_pose_estimator.cpp)
target_include_directories(wmm_merger PUBLIC include)
target_link_libraries(wmm_merger PUBLIC wmm_core opencv_imgcodecs Threads::Threads)
set_target_properties(wmm_merger PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(wmm_merger_ros src/merger/merger_ros.cpp src/merger/merger_conversions.cpp
  src/merger/merger_discovery.cpp src/merger/merger_grids.cpp src/merger/merger_markers.cpp
  src/merger/merger_publish.cpp src/merger/camera_streams.cpp
  src/merger/merger_services.cpp
  src/merger/merger_params.cpp
  src/merger/merger_status.cpp
  src/merger/merger_diagnostics.cpp src/merger/merger_reconfigure.cpp)
target_include_directories(wmm_merger_ros PUBLIC include)
target_include_directories(wmm_merger_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wmm_merger_ros PUBLIC wmm_merger wmm_lcm ${catkin_LIBRARIES})
target_compile_definitions(wmm_merger_ros PRIVATE WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(wmm_merger_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
# The WiFi alignment of grid maps is refined by MRPT's ICP on the grids when the grid mapper
# component is built (grid_mapper/grid_refinement.h); without it, the WiFi estimate alone.
if(TARGET wmm_grid_mapper_core)
  target_link_libraries(wmm_merger_ros PUBLIC wmm_grid_mapper_core)
  target_compile_definitions(wmm_merger_ros PRIVATE WMM_HAVE_GRID_REFINEMENT)
endif()
set_target_properties(wmm_merger_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(merger_node src/merger/merger_node.cpp)
target_link_libraries(merger_node wmm_merger_ros)

add_library(wmm_merger_nodelet src/merger/merger_nodelet.cpp)
target_link_libraries(wmm_merger_nodelet wmm_merger_ros)

# Receipt -> publication latency of the live engine (bench/merger.sh runs it).
add_executable(wmm_merger_bench bench/merger_bench.cpp bench/merger_bench_extend.cpp)
target_link_libraries(wmm_merger_bench wmm_merger)

install(TARGETS wmm_merger wmm_merger_ros wmm_merger_nodelet merger_node wmm_merger_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  file(GLOB WMM_MERGER_TESTS CONFIGURE_DEPENDS test/merger/test_*.cpp)
  catkin_add_gtest(wmm_merger_test test/test_main.cpp ${WMM_MERGER_TESTS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET wmm_merger_test)
    target_link_libraries(wmm_merger_test wmm_merger_ros wmm_cli)
    target_compile_definitions(wmm_merger_test PRIVATE WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
    add_dependencies(wmm_merger_test wmm)
  endif()
  find_package(rostest REQUIRED)
  add_rostest(test/merger/merger.test DEPENDENCIES merger_node wmm ${PROJECT_NAME}_generate_messages_py)
  add_rostest(test/merger/merger_fleet.test DEPENDENCIES merger_node ${PROJECT_NAME}_generate_messages_py)
  add_rostest(test/merger/merger_diagnostics.test
    DEPENDENCIES merger_node wmm ${PROJECT_NAME}_generate_messages_py ${PROJECT_NAME}_gencfg)
  # rviz/merger.rviz under Xvfb (xvfb, .ci/debs.txt) on the merger's output.
  add_rostest(test/merger/merger_rviz.test DEPENDENCIES merger_node wmm ${PROJECT_NAME}_generate_messages_py)
endif()
