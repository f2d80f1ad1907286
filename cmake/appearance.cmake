# Camera robot: appearance-graph builder. ROS-free core `wmm_appearance`, the
# `wmm appearance` command, the bench, and the ROS glue (node appearance_mapper and nodelet
# wifi_map_merge/AppearanceMapperNodelet). See docs/appearance.md.

add_library(wmm_appearance
  src/appearance/features.cpp
  src/appearance/vocabulary.cpp
  src/appearance/wifi_assigner.cpp
  src/appearance/graph_builder.cpp
  src/appearance/keyframe_selector.cpp
  src/appearance/offline_input.cpp
  src/appearance/synthetic_scenes.cpp)
target_include_directories(wmm_appearance PUBLIC include)
target_link_libraries(wmm_appearance PUBLIC wmm_core ${OpenCV_LIBS})
set_target_properties(wmm_appearance PROPERTIES POSITION_INDEPENDENT_CODE ON)

target_link_libraries(wmm wmm_appearance)

add_executable(wmm_appearance_bench src/appearance/bench_appearance.cpp)
target_link_libraries(wmm_appearance_bench wmm_appearance)

# ROS glue: one class (AppearanceMapper) behind the node and the nodelet. With the lcm
# component built, it can also publish every vertex over LCM (~lcm_url, docs/appearance.md).
add_library(wmm_appearance_ros src/appearance/ros/appearance_mapper.cpp
  src/appearance/ros/appearance_mapper_params.cpp src/appearance/ros/appearance_conversions.cpp
  src/appearance/ros/appearance_mapper_status.cpp src/appearance/ros/lcm_uplink.cpp
  src/appearance/ros/appearance_bag.cpp)
target_include_directories(wmm_appearance_ros PUBLIC include)
target_include_directories(wmm_appearance_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wmm_appearance_ros PUBLIC wmm_appearance ${catkin_LIBRARIES})
add_dependencies(wmm_appearance_ros ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(wmm_appearance_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET wmm_lcm)
  target_link_libraries(wmm_appearance_ros PRIVATE wmm_lcm)
  target_compile_definitions(wmm_appearance_ros PRIVATE WMM_APPEARANCE_WITH_LCM=1)
endif()

# `wmm appearance --bag` reads a bag through the node's steps (rosbag, cv_bridge).
target_link_libraries(wmm wmm_appearance_ros)
add_dependencies(wmm ${PROJECT_NAME}_generate_messages_cpp)

add_executable(appearance_mapper src/appearance/ros/appearance_mapper_node.cpp)
target_link_libraries(appearance_mapper wmm_appearance_ros)

add_library(wmm_appearance_nodelet src/appearance/ros/appearance_mapper_nodelet.cpp)
target_link_libraries(wmm_appearance_nodelet wmm_appearance_ros)

install(TARGETS wmm_appearance wmm_appearance_bench wmm_appearance_ros appearance_mapper
                wmm_appearance_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(wmm_appearance_test test/test_main.cpp
    test/appearance/test_features.cpp
    test/appearance/test_graph_builder.cpp
    test/appearance/test_wifi_assigner.cpp
    test/appearance/test_keyframe_selector.cpp
    test/appearance/test_offline_command.cpp
    test/appearance/test_vocabulary.cpp
    test/appearance/test_appearance_bag.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET wmm_appearance_test)
    # The bag reader (test_appearance_bag.cpp) is ROS glue: wmm_appearance_ros.
    target_link_libraries(wmm_appearance_test wmm_appearance wmm_appearance_ros)
    target_compile_definitions(wmm_appearance_test PRIVATE WMM_TOOL_PATH="$<TARGET_FILE:wmm>")
    add_dependencies(wmm_appearance_test wmm ${PROJECT_NAME}_generate_messages_cpp)
  endif()

  # The node end to end, its LCM uplink included (needs the lcm component).
  if(TARGET wmm_lcm)
    find_package(rostest REQUIRED)
    add_executable(wmm_appearance_mapper_rostest test/appearance/rostest_appearance_mapper.cpp)
    target_link_libraries(wmm_appearance_mapper_rostest wmm_appearance_ros wmm_lcm
      ${GTEST_LIBRARIES})
    target_include_directories(wmm_appearance_mapper_rostest SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
    add_rostest(test/appearance/appearance_mapper.test
      DEPENDENCIES wmm_appearance_mapper_rostest appearance_mapper)
    add_rostest(test/appearance/appearance_mapper_nodelet.test
      DEPENDENCIES wmm_appearance_mapper_rostest wmm_appearance_nodelet)
    # ~image_transport compressed: JPEG frames on camera/image_raw/compressed.
    add_executable(wmm_appearance_compressed_rostest
      test/appearance/rostest_appearance_compressed.cpp)
    target_link_libraries(wmm_appearance_compressed_rostest wmm_appearance_ros ${GTEST_LIBRARIES})
    target_include_directories(wmm_appearance_compressed_rostest SYSTEM PRIVATE
      ${GTEST_INCLUDE_DIRS})
    add_rostest(test/appearance/appearance_mapper_compressed.test
      DEPENDENCIES wmm_appearance_compressed_rostest appearance_mapper)
  endif()

endif()
