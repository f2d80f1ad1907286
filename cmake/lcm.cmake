# LCM link between camera robots and the merger (docs/lcm.md): message types lcm/*.lcm,
# generated at build time with Debian's /usr/bin/lcm-gen (never the PyPI wheel's), the
# ROS-free library wmm_lcm, the tool wmm_lcm_tool and the test wmm_lcm_test.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(WMM_LCM QUIET lcm)
endif()
find_package(OpenSSL QUIET)
find_program(WMM_LCM_GEN lcm-gen PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT WMM_LCM_FOUND OR NOT OPENSSL_FOUND OR NOT WMM_LCM_GEN)
  message(WARNING "wmm_lcm skipped: needs pkg-config lcm, OpenSSL and /usr/bin/lcm-gen "
                  "(liblcm-dev liblcm-bin libssl-dev in .ci/debs.txt; run make deps)")
  return()
endif()

set(WMM_LCM_TYPES header_t vertex_t heartbeat_t resend_request_t placement_t result_t)
set(WMM_LCM_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcm_gen)
set(WMM_LCM_SOURCES_LCM)
set(WMM_LCM_HEADERS_GEN)
foreach(type ${WMM_LCM_TYPES})
  list(APPEND WMM_LCM_SOURCES_LCM ${CMAKE_CURRENT_SOURCE_DIR}/lcm/${type}.lcm)
  list(APPEND WMM_LCM_HEADERS_GEN ${WMM_LCM_GEN_DIR}/wmm/${type}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${WMM_LCM_HEADERS_GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${WMM_LCM_GEN_DIR}
  COMMAND ${WMM_LCM_GEN} --cpp --cpp-hpath ${WMM_LCM_GEN_DIR} ${WMM_LCM_SOURCES_LCM}
  DEPENDS ${WMM_LCM_SOURCES_LCM}
  COMMENT "lcm-gen: C++ types of package wmm"
  VERBATIM)
add_custom_target(wmm_lcm_types DEPENDS ${WMM_LCM_HEADERS_GEN})

file(GLOB WMM_LCM_LIB_SOURCES CONFIGURE_DEPENDS src/lcm/*.cpp)
add_library(wmm_lcm ${WMM_LCM_LIB_SOURCES})
add_dependencies(wmm_lcm wmm_lcm_types)
target_include_directories(wmm_lcm PUBLIC include ${WMM_LCM_GEN_DIR} ${EIGEN3_INCLUDE_DIR})
target_include_directories(wmm_lcm SYSTEM PUBLIC ${WMM_LCM_INCLUDE_DIRS})
target_link_libraries(wmm_lcm PUBLIC ${WMM_LCM_LDFLAGS} OpenSSL::Crypto)
set_target_properties(wmm_lcm PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Sends an appearance map or receives vertices over real LCM: the other end of the Python
# interoperability tests, and a manual tool (wmm_lcm_tool --help).
add_executable(wmm_lcm_tool src/lcm/tool/wmm_lcm_tool.cpp)
target_link_libraries(wmm_lcm_tool wmm_lcm wmm_core)

install(TARGETS wmm_lcm wmm_lcm_tool
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY lcm/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/lcm)

if(CATKIN_ENABLE_TESTING)
  file(GLOB WMM_LCM_TESTS CONFIGURE_DEPENDS test/lcm/*.cpp)
  catkin_add_gtest(wmm_lcm_test test/test_main.cpp ${WMM_LCM_TESTS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET wmm_lcm_test)
    target_link_libraries(wmm_lcm_test wmm_lcm)
  endif()
endif()
