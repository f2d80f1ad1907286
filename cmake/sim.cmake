# The built-in simulated team (docs/sim.md): the ROS-free library wmm_sim behind `wmm gen` and
# `wmm realdata`, and wmm_sim_ros, the rosbag writer behind `wmm simulate`.
find_package(ZLIB REQUIRED)

file(GLOB WMM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp)
add_library(wmm_sim ${WMM_SIM_SOURCES})
target_include_directories(wmm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmm_sim PUBLIC wmm_core ZLIB::ZLIB)
set_target_properties(wmm_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS messages and rosbag; its header team_bags.h has no ROS include, so wmm stays ROS-free
# at compile time.
add_library(wmm_sim_ros src/sim_ros/conversions.cpp src/sim_ros/team_bags.cpp)
target_include_directories(wmm_sim_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wmm_sim_ros PUBLIC wmm_sim opencv_imgcodecs ${catkin_LIBRARIES})
add_dependencies(wmm_sim_ros ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(wmm_sim_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)

# `wmm gen`, `wmm realdata` and `wmm simulate` (src/tools/cmd_*.cpp, listed in the root
# CMakeLists) are compiled into wmm.
target_link_libraries(wmm wmm_sim wmm_sim_ros)

install(TARGETS wmm_sim wmm_sim_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Physics and files of the ROS-free simulation.
  catkin_add_gtest(wmm_sim_test test/test_main.cpp test/sim/test_sim_world.cpp test/sim/test_sim_radio.cpp
    test/sim/test_sim_team.cpp test/sim/test_sim_realdata.cpp
    test/sim/test_sim_sensors.cpp test/sim/test_sim_true_grid.cpp
    test/sim/test_sim_relabel.cpp test/sim/test_sim_grid_team.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wmm_sim_test wmm_sim opencv_imgcodecs opencv_features2d)
  target_compile_definitions(wmm_sim_test PRIVATE
    WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
  add_dependencies(wmm_sim_test wmm)

  # The bags read back with rosbag::View.
  catkin_add_gtest(wmm_sim_ros_test test/test_main.cpp test/sim/test_sim_bags.cpp
    test/sim/test_sim_bags_team.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(wmm_sim_ros_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(wmm_sim_ros_test wmm_sim_ros)
  target_compile_definitions(wmm_sim_ros_test PRIVATE
    WMM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
  add_dependencies(wmm_sim_ros_test wmm ${PROJECT_NAME}_generate_messages_cpp)
endif()
