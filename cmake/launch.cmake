# The launch files of launch_xml/: each is loaded by roslaunch-check with the
# argument combinations that matter (nodelet on/off, with/without a key file, in a namespace),
# and a rostest starts merger.launch as a nodelet and sees its topics. Included by the root
# CMakeLists.txt after the components, so that a launch file is checked only when the
# executables it starts are built.
if(NOT CATKIN_ENABLE_TESTING)
  return()
endif()
find_package(roslaunch REQUIRED)
find_package(rostest REQUIRED)

# The team key file of the "with key file" cases: roslaunch only passes the path on to the
# node as a parameter, so the file need not exist for the check.
set(WMM_LAUNCH_KEY /etc/wifi_map_merge/team.key)

# One roslaunch_add_file_check per case of CASES: "defaults", or the case's arguments joined by
# "|" (name:=value launch arguments; ROS_NAMESPACE=ns checks the file as launched in ns).
function(wmm_launch_checks launch_file)
  cmake_parse_arguments(arg "" "" "CASES;DEPENDENCIES" ${ARGN})
  foreach(case ${arg_CASES})
    string(REPLACE "|" ";" case_args "${case}")
    if(case STREQUAL "defaults")
      set(case_args "")
    endif()
    roslaunch_add_file_check(launch_xml/${launch_file} ${case_args}
      DEPENDENCIES ${arg_DEPENDENCIES})
  endforeach()
endfunction()

if(TARGET grid_mapper AND TARGET wmm_grid_mapper_nodelet)
  wmm_launch_checks(grid_robot.launch
    CASES defaults "nodelet:=true" "nodelet:=true|nodelet_manager:=robot_manager"
          "wifi_scanner:=true" "use_sim_time:=true|ROS_NAMESPACE=robot1"
          "nodelet:=true|ROS_NAMESPACE=robot1"
    DEPENDENCIES grid_mapper wmm_grid_mapper_nodelet)
endif()

if(TARGET appearance_mapper AND TARGET wmm_appearance_nodelet)
  wmm_launch_checks(camera_robot.launch
    CASES defaults "nodelet:=true" "nodelet:=true|nodelet_manager:=robot_manager"
          "lcm_key_file:=${WMM_LAUNCH_KEY}" "nodelet:=true|lcm_key_file:=${WMM_LAUNCH_KEY}"
          "lcm_url:=|ROS_NAMESPACE=robot2" "nodelet:=true|ROS_NAMESPACE=robot2"
    DEPENDENCIES appearance_mapper wmm_appearance_nodelet)
endif()

if(TARGET merger_node AND TARGET wmm_merger_nodelet)
  wmm_launch_checks(merger.launch
    CASES defaults "nodelet:=true" "nodelet:=true|nodelet_manager:=fleet_manager"
          "lcm_key_file:=${WMM_LAUNCH_KEY}" "nodelet:=true|lcm_key_file:=${WMM_LAUNCH_KEY}"
          "rviz:=true|use_sim_time:=true" "journal:=/tmp/wmm.journal|ROS_NAMESPACE=fleet"
          "nodelet:=true|ROS_NAMESPACE=fleet"
    DEPENDENCIES merger_node wmm_merger_nodelet)
  add_rostest(test/launch/merger_launch_nodelet.test
    DEPENDENCIES wmm_merger_nodelet ${PROJECT_NAME}_generate_messages_py)
endif()

if(TARGET grid_mapper AND TARGET appearance_mapper AND TARGET merger_node)
  wmm_launch_checks(demo.launch
    CASES "sim_dir:=/tmp/sim" "sim_dir:=/tmp/sim|headless:=true"
          "sim_dir:=/tmp/sim|headless:=true|grid_robots:=2"
    DEPENDENCIES grid_mapper appearance_mapper merger_node)
endif()

if(TARGET grid_mapper)
  wmm_launch_checks(demo_grid_robot.launch
    CASES "robot:=grid_robot_b|map_name:=b" DEPENDENCIES grid_mapper)
endif()

if(TARGET wifi_logger AND TARGET wmm_wifi_logger_nodelet)
  wmm_launch_checks(wifi_logger.launch
    CASES defaults "nodelet:=true" "nodelet:=true|nodelet_manager:=robot_manager"
          "wifi_scanner:=true" "use_sim_time:=true|ROS_NAMESPACE=robot1"
          "nodelet:=true|ROS_NAMESPACE=robot1"
    DEPENDENCIES wifi_logger wmm_wifi_logger_nodelet)
endif()

if(TARGET wifi_map_server)
  wmm_launch_checks(wifi_map_server.launch
    CASES "directory:=/tmp/grid_a" "directory:=/tmp/grid_a|map_name:=a|ROS_NAMESPACE=robot3"
    DEPENDENCIES wifi_map_server)
endif()
