# Installs the SDK (the simulator's C API included) into a staging prefix and builds
# samples/c_consumer against the installed tree four ways: find_package(IntentNav) with the shared and with the static library, and
# pkg-config with a C compiler, dynamic and --static. Each consumer must run and exit 0.
# With WITH_LEARNED, a C program against the installed tree also loads the learned selector
# module from that tree (beside the installed core), with no libtorch mapped before.
# Usage: cmake -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DCC= -DGENERATOR= [-DWITH_LEARNED=ON]
#              -P consume.cmake
set(staging ${WORK_DIR}/staging)
file(REMOVE_RECURSE ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${staging})
foreach(f include/intentnav/intentnav.h lib/libintentnav.a lib/cmake/IntentNav/IntentNavConfig.cmake
          lib/cmake/IntentNav/IntentNavConfigVersion.cmake lib/pkgconfig/intentnav.pc
          include/intentnav/intentnav_sim.h lib/cmake/IntentNav/IntentNavSimTargets.cmake
          lib/pkgconfig/intentnav-sim.pc)
  file(GLOB hit ${staging}/${f} ${staging}/lib/*/${f})
  string(REPLACE "lib/" "lib/*/" alt "${f}")
  file(GLOB hit2 ${staging}/${alt})
  if(NOT hit AND NOT hit2)
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Only the C headers are public: no C++ header may be installed.
file(GLOB_RECURSE headers RELATIVE ${staging}/include ${staging}/include/*)
set(expected_headers
    "intentnav/intentnav.h;intentnav/intentnav_export.h;intentnav/intentnav_selector_module.h;intentnav/intentnav_sim.h")
if(WITH_DDS)
  set(expected_headers "intentnav/intentnav.h;intentnav/intentnav_dds.h;intentnav/intentnav_export.h;intentnav/intentnav_selector_module.h;intentnav/intentnav_sim.h;intentnav/intentnav_sim_dds.h")
  # The simulated DDS robots' library and its CMake and pkg-config files.
  foreach(f libintentnav-sim-dds.so.1 cmake/IntentNav/IntentNavSimDdsTargets.cmake
            pkgconfig/intentnav-sim-dds.pc)
    file(GLOB hit ${staging}/lib/${f} ${staging}/lib/*/${f})
    if(NOT hit)
      message(FATAL_ERROR "not installed: lib/${f}")
    endif()
  endforeach()
endif()
if(NOT headers STREQUAL expected_headers)
  message(FATAL_ERROR "installed headers: ${headers}")
endif()
file(GLOB_RECURSE so ${staging}/*/libintentnav.so.1)
get_filename_component(libdir "${so}" DIRECTORY)

foreach(kind shared static)
  set(static OFF)
  if(kind STREQUAL static)
    set(static ON)
  endif()
  run("configure find_package consumer (${kind})" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/samples/c_consumer
      -B ${WORK_DIR}/cmake-${kind} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
      -DCMAKE_PREFIX_PATH=${staging} -DUSE_STATIC=${static})
  run("build find_package consumer (${kind})" ${CMAKE_COMMAND} --build ${WORK_DIR}/cmake-${kind})
  run("run find_package consumer (${kind})" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir}
      ${WORK_DIR}/cmake-${kind}/c_consumer)
endforeach()

# pkg-config, as a Makefile-based vendor build would use it.
set(ENV{PKG_CONFIG_PATH} ${libdir}/pkgconfig)
execute_process(COMMAND pkg-config --cflags --libs intentnav-sim intentnav OUTPUT_VARIABLE flags
                RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config does not find intentnav.pc")
endif()
execute_process(COMMAND pkg-config --modversion intentnav OUTPUT_VARIABLE version
                OUTPUT_STRIP_TRAILING_WHITESPACE)
message(STATUS "pkg-config: intentnav ${version}: ${flags}")
separate_arguments(flag_list UNIX_COMMAND "${flags}")
run("build pkg-config consumer" ${CC} -std=c99 -Wall -Werror -DINTENTNAV_CONSUMER_WITH_SIM
    ${SOURCE_DIR}/samples/c_consumer/main.c
    ${flag_list} -o ${WORK_DIR}/c_consumer_pc)
run("run pkg-config consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir}
    ${WORK_DIR}/c_consumer_pc)

# pkg-config --static with the archive: the Libs.private list must be complete.
# The simulator stays shared (-lintentnav-sim); only the SDK's own library is the archive.
execute_process(COMMAND pkg-config --libs intentnav-sim OUTPUT_VARIABLE sim_flags
                OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND pkg-config --static --libs intentnav OUTPUT_VARIABLE static_flags
                OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "-lintentnav " "-l:libintentnav.a " static_flags "${static_flags} ")
string(REPLACE "-lintentnav " "" sim_flags "${sim_flags} ")
set(static_flags "${sim_flags} ${static_flags}")
separate_arguments(static_list UNIX_COMMAND "${static_flags}")
execute_process(COMMAND pkg-config --cflags intentnav OUTPUT_VARIABLE cflags
                OUTPUT_STRIP_TRAILING_WHITESPACE)
separate_arguments(cflag_list UNIX_COMMAND "${cflags}")
run("build pkg-config --static consumer" ${CC} -std=c99 -Wall -Werror -DINTENTNAV_CONSUMER_WITH_SIM
    ${SOURCE_DIR}/samples/c_consumer/main.c ${cflag_list} ${static_list}
    -o ${WORK_DIR}/c_consumer_pc_static)
run("run pkg-config --static consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir}
    ${WORK_DIR}/c_consumer_pc_static)

if(WITH_LEARNED)
  execute_process(COMMAND ${CC} -std=c99 -Wall -Werror ${SOURCE_DIR}/tests/install/module_probe.c
                  -I${staging}/include -L${libdir} -lintentnav -o ${WORK_DIR}/module_probe
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "module_probe does not build against the installed tree")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir} ${WORK_DIR}/module_probe
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(FIND "${out}" "${libdir}/intentnav/modules/libintentnav-learned.so" at)
  if(NOT rc EQUAL 0 OR at LESS 0)
    message(FATAL_ERROR "the learned module was not loaded from the install (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endif()

# The DDS adapters' C API from the installed tree (libintentnav-dds, WITH_DDS): a C program
# with the installed header only, linked with -lintentnav-dds -lintentnav, then with
# pkg-config intentnav-dds.
if(WITH_DDS)
  run("build dds probe against the install" ${CC} -std=c99 -Wall -Werror
      ${SOURCE_DIR}/tests/install/dds_probe.c -I${staging}/include -L${libdir} -lintentnav-dds
      -lintentnav -o ${WORK_DIR}/dds_probe)
  run("run dds probe" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir} ${WORK_DIR}/dds_probe)
  set(ENV{PKG_CONFIG_PATH} ${libdir}/pkgconfig)
  execute_process(COMMAND pkg-config --cflags --libs intentnav-dds OUTPUT_VARIABLE dds_flags
                  RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config intentnav-dds failed")
  endif()
  separate_arguments(dds_flag_list UNIX_COMMAND "${dds_flags}")
  run("build dds probe with pkg-config" ${CC} -std=c99 -Wall -Werror
      ${SOURCE_DIR}/tests/install/dds_probe.c ${dds_flag_list} -o ${WORK_DIR}/dds_probe_pc)
endif()
