# The WiFi log of a robot running any SLAM (poses from tf) and the server of saved grid maps:
# ROS-free wmm_wifi_logger_core, the glue library, node/nodelet `wifi_logger` and node
# `wifi_map_server`. Shares the WiFi log and the message conversions of cmake/grid_mapper.cmake
# (wmm_wifi_log, wmm_wifi_msgs), so it comes after it. See docs/wifi_logger.md.
if(NOT TARGET wmm_wifi_msgs)
  message(STATUS "wifi_map_merge: wifi_logger needs the grid_mapper component; not built")
  return()
endif()

# ROS-free: the tf-placed WiFi log and the saved-folder reader.
add_library(wmm_wifi_logger_core
  src/wifi_logger/tf_wifi_log.cpp
  src/wifi_logger/saved_map.cpp)
target_include_directories(wmm_wifi_logger_core PUBLIC include)
target_link_libraries(wmm_wifi_logger_core PUBLIC wmm_wifi_log)
set_target_properties(wmm_wifi_logger_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS glue of both nodes.
add_library(wmm_wifi_logger
  src/wifi_logger/wifi_logger_ros.cpp
  src/wifi_logger/wifi_logger_diagnostics.cpp
  src/wifi_logger/wifi_map_server_ros.cpp)
target_include_directories(wmm_wifi_logger PUBLIC include)
target_include_directories(wmm_wifi_logger SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wmm_wifi_logger PUBLIC wmm_wifi_logger_core wmm_wifi_msgs ${catkin_LIBRARIES})
add_dependencies(wmm_wifi_logger ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(wmm_wifi_logger PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(wifi_logger src/wifi_logger/wifi_logger_node.cpp)
target_link_libraries(wifi_logger wmm_wifi_logger)
add_library(wmm_wifi_logger_nodelet src/wifi_logger/wifi_logger_nodelet.cpp)
target_link_libraries(wmm_wifi_logger_nodelet wmm_wifi_logger)
add_executable(wifi_map_server src/wifi_logger/wifi_map_server_node.cpp)
target_link_libraries(wifi_map_server wmm_wifi_logger)

install(TARGETS wmm_wifi_logger_core wmm_wifi_logger wmm_wifi_logger_nodelet wifi_logger
  wifi_map_server
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(wmm_wifi_logger_test test/test_main.cpp
    test/wifi_logger/test_tf_wifi_log.cpp
    test/wifi_logger/test_saved_map.cpp
    test/wifi_logger/test_wifi_logger_diagnostics.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wmm_wifi_logger_test wmm_wifi_logger)
  target_compile_definitions(wmm_wifi_logger_test PRIVATE
    WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(CATKIN_ENABLE_TESTING AND TARGET wmm_sim_ros)
  # On the simulated team's bag (made at test time by `wmm simulate`, so only with the sim
  # component): against grid_mapper, and a map -> odom jump.
  find_package(rostest REQUIRED)
  add_executable(wmm_wifi_logger_rostest test/test_main.cpp test/wifi_logger/rostest_wifi_logger.cpp)
  target_link_libraries(wmm_wifi_logger_rostest wmm_wifi_msgs ${GTEST_LIBRARIES})
  target_include_directories(wmm_wifi_logger_rostest SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
  target_compile_definitions(wmm_wifi_logger_rostest PRIVATE WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
  add_dependencies(wmm_wifi_logger_rostest wmm grid_mapper wifi_logger)
  add_rostest(test/wifi_logger/wifi_logger_vs_grid_mapper.test
    DEPENDENCIES wmm_wifi_logger_rostest grid_mapper wifi_logger wmm)
  add_rostest(test/wifi_logger/wifi_logger_jump.test
    DEPENDENCIES wmm_wifi_logger_rostest wifi_logger wmm)
endif()

if(CATKIN_ENABLE_TESTING)
  # A saved folder of test/data/wifi_map_server served; malformed ones refused.
  add_rostest(test/wifi_logger/wifi_map_server.test
    DEPENDENCIES wifi_map_server wifi_logger ${PROJECT_NAME}_generate_messages_py)
  # wifi_logger.launch as a nodelet in a namespace, fed tf and WiFi scans by the test.
  add_rostest(test/wifi_logger/wifi_logger_launch_nodelet.test
    DEPENDENCIES wmm_wifi_logger_nodelet ${PROJECT_NAME}_generate_messages_py)
  # The front ends' /diagnostics: wifi_logger as a nodelet, grid_mapper as a node.
  add_rostest(test/wifi_logger/front_end_diagnostics.test
    DEPENDENCIES wmm_wifi_logger_nodelet grid_mapper ${PROJECT_NAME}_generate_messages_py)
endif()
