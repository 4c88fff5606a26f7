# CAN adapters against independent peers: gtests over simulated time (the far side counts
# raw frames, written from the protocol manuals, not the SDK's codecs) and python-can peers
# on the far side of an emulated slcan adapter (peers/), driving the SDK's host program.
add_executable(intentnav_can_peer_tests test_command_timeline.cpp test_fault_latching.cpp
  test_odometry_rereference.cpp)
target_link_libraries(intentnav_can_peer_tests PRIVATE intentnav_static intentnav_can
  GTest::gtest_main)
gtest_discover_tests(intentnav_can_peer_tests DISCOVERY_TIMEOUT 60)

add_executable(intentnav_slcan_peer_host slcan_peer_host.cpp)
target_link_libraries(intentnav_slcan_peer_host PRIVATE intentnav_static intentnav_can)

# Each runs 1-4.5 s of wall time (python3-can, Debian: packaging/install-deps.sh).
set(_peers ${CMAKE_CURRENT_SOURCE_DIR}/peers)
set(_platform ${PROJECT_SOURCE_DIR}/configs/platform)
foreach(_case agilex:latch agilex:powercycle agilex:bitrate750 cia402:tpdo_silent)
  string(REPLACE ":" ";" _parts ${_case})
  list(GET _parts 0 _protocol)
  list(GET _parts 1 _scenario)
  if(_protocol STREQUAL "agilex")
    set(_config ${_platform}/agilex_scout.yaml)
  else()
    set(_config ${_platform}/cia402_mecanum.yaml)
  endif()
  add_test(NAME can_peer_${_protocol}_${_scenario}
    COMMAND /usr/bin/python3 ${_peers}/${_protocol}_peer.py
            $<TARGET_FILE:intentnav_slcan_peer_host> ${_config} ${_scenario})
  set_tests_properties(can_peer_${_protocol}_${_scenario} PROPERTIES TIMEOUT 30)
endforeach()
