# Builds the Debian packages with CPack, checks their names, dependencies and contents,
# unpacks them into a staging root (dpkg-deb -x, as dpkg would lay them out under /) and
# builds and runs samples/c_consumer against that root with find_package and pkg-config,
# then runs the Python bindings' tests against the packaged library. The core runtime package
# must not depend on libtorch, Cyclone DDS or GDAL; the learned selector is its own package
# (WITH_LEARNED), loaded from the packaged module directory on demand. The simulator's C API
# is its own pair of packages (libintentnav-sim1, libintentnav-sim-dev): the core packages
# carry no simulator and no test double.
# Usage: cmake -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DCC= -DGENERATOR= -DVERSION=
#              [-DWITH_LEARNED=ON] [-DWITH_DDS=ON] [-DWITH_VLM=ON] -P debian_packages.cmake
file(REMOVE_RECURSE ${WORK_DIR})
set(root ${WORK_DIR}/root)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
  message(STATUS "${what}: ok")
endfunction()

run("cpack" cpack -G DEB -B ${WORK_DIR}/debs --config ${BUILD_DIR}/CPackConfig.cmake)
set(packages libintentnav1 libintentnav-dev intentnav-tools libintentnav-sim1 libintentnav-sim-dev)
if(WITH_LEARNED)
  list(APPEND packages intentnav-learned)
endif()
if(WITH_DDS)
  list(APPEND packages libintentnav-dds1 libintentnav-sim-dds1)
endif()
if(WITH_VLM)
  list(APPEND packages intentnav-vlm)
endif()
foreach(pkg ${packages})
  set(deb ${WORK_DIR}/debs/${pkg}_${VERSION}_amd64.deb)
  if(NOT EXISTS ${deb})
    file(GLOB debs ${WORK_DIR}/debs/*.deb)
    message(FATAL_ERROR "missing ${deb}; built: ${debs}")
  endif()
  run("dpkg-deb -f ${pkg}" dpkg-deb -f ${deb} Depends)
  set(depends_${pkg} "${last_output}")
  run("dpkg-deb -c ${pkg}" dpkg-deb -c ${deb})
  set(contents_${pkg} "${last_output}")
  run("dpkg-deb -x ${pkg}" dpkg-deb -x ${deb} ${root})
endforeach()
# Arguments in pairs: each needle must be found in the variable before it (a package's
# Depends or contents).
function(expect_all)
  list(LENGTH ARGN n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET ARGN ${i} var)
    list(GET ARGN ${j} needle)
    string(FIND "${${var}}" "${needle}" at)
    if(at LESS 0)
      message(FATAL_ERROR "${var} lacks '${needle}':\n${${var}}")
    endif()
  endforeach()
endfunction()
expect_all(
    "depends_libintentnav1;libopencv-core" "depends_libintentnav1;libyaml-cpp"
    "depends_libintentnav1;libfcl" "depends_libintentnav1;libpng16-16" "depends_libintentnav1;libjpeg62-turbo"
    "depends_libintentnav-dev;libintentnav1 (= ${VERSION})" "depends_libintentnav-dev;libpng-dev"
    "contents_libintentnav1;./usr/lib/libintentnav.so.${VERSION}" "contents_libintentnav-dev;./usr/include/intentnav/intentnav.h"
    "contents_libintentnav-dev;./usr/include/intentnav/intentnav_selector_module.h"
    "contents_libintentnav-dev;./usr/lib/libintentnav.a" "contents_libintentnav-dev;IntentNavConfig.cmake"
    "contents_libintentnav-dev;./usr/lib/pkgconfig/intentnav.pc" "contents_intentnav-tools;./usr/bin/intentnav-sim"
    "contents_libintentnav1;./usr/share/intentnav/configs/habitat_sim.yaml"
    "contents_libintentnav-dev;./usr/share/intentnav/samples/wheeled_can/main.c"
    "contents_libintentnav-dev;./usr/share/intentnav/samples/CMakeLists.txt"
    "contents_libintentnav1;./usr/share/intentnav/configs/platform/agilex_scout.yaml"
    "contents_libintentnav-sim1;./usr/lib/libintentnav-sim.so.${VERSION}"
    "contents_libintentnav-sim-dev;./usr/include/intentnav/intentnav_sim.h"
    "contents_libintentnav-sim-dev;IntentNavSimTargets.cmake"
    "contents_libintentnav-sim-dev;./usr/lib/pkgconfig/intentnav-sim.pc"
    "depends_libintentnav-sim-dev;libintentnav-sim1 (= ${VERSION})"
    "depends_libintentnav-sim-dev;libintentnav-dev (= ${VERSION})")
# No test double in the core: the simulator's header and library are only in its packages.
foreach(leak "intentnav_sim.h" "libintentnav-sim" "IntentNavSimTargets")
  foreach(pkg libintentnav1 libintentnav-dev)
    string(FIND "${contents_${pkg}}" "${leak}" at)
    if(at GREATER_EQUAL 0)
      message(FATAL_ERROR "${pkg} contains ${leak}")
    endif()
  endforeach()
endforeach()
# The core runtime package pulls in none of the heavy stacks (it encodes PNG and JPEG with
# libpng and libjpeg: opencv_imgcodecs brings about 140 libraries; libcurl is the VLM
# module's alone).
foreach(heavy libtorch cyclonedds libddsc gdal libopencv-imgcodecs libcurl)
  string(FIND "${depends_libintentnav1}" "${heavy}" at)
  if(at GREATER_EQUAL 0)
    message(FATAL_ERROR "libintentnav1 depends on ${heavy}:\n${depends_libintentnav1}")
  endif()
endforeach()
if(WITH_LEARNED)
  expect_all(
      "depends_intentnav-learned;libintentnav1 (= ${VERSION})" "depends_intentnav-learned;libtorch"
      "contents_intentnav-learned;./usr/lib/intentnav/modules/libintentnav-learned.so.${VERSION}"
      "contents_intentnav-learned;./usr/share/intentnav/models/intentnav_selector/model.json")
  string(FIND "${contents_libintentnav1}" "intentnav_selector/" at)
  if(at GREATER_EQUAL 0)
    message(FATAL_ERROR "libintentnav1 carries the learned model")
  endif()
endif()
# The DDS adapters' package: its own library and header, the core by version, Cyclone DDS.
if(WITH_DDS)
  expect_all(
      "depends_libintentnav-dds1;libintentnav1 (= ${VERSION})" "depends_libintentnav-dds1;libddsc"
      "contents_libintentnav-dds1;./usr/lib/libintentnav-dds.so.${VERSION}"
      "contents_libintentnav-dds1;./usr/include/intentnav/intentnav_dds.h"
      "contents_libintentnav-dds1;./usr/lib/pkgconfig/intentnav-dds.pc"
      "contents_libintentnav-sim-dds1;./usr/lib/libintentnav-sim-dds.so.${VERSION}"
      "contents_libintentnav-sim-dds1;./usr/include/intentnav/intentnav_sim_dds.h"
      "contents_libintentnav-sim-dds1;IntentNavSimDdsTargets.cmake"
      "contents_libintentnav-sim-dds1;./usr/lib/pkgconfig/intentnav-sim-dds.pc"
      "depends_libintentnav-sim-dds1;libintentnav-dds1 (= ${VERSION})"
      "depends_libintentnav-sim-dds1;libintentnav-sim1 (= ${VERSION})")
  # The simulated robots are not in the adapters' package.
  foreach(leak "intentnav_sim_dds.h" "libintentnav-sim-dds" "IntentNavSimDdsTargets")
    string(FIND "${contents_libintentnav-dds1}" "${leak}" at)
    if(at GREATER_EQUAL 0)
      message(FATAL_ERROR "libintentnav-dds1 contains ${leak}")
    endif()
  endforeach()
endif()
if(WITH_VLM)
  expect_all(
      "depends_intentnav-vlm;libintentnav1 (= ${VERSION})" "depends_intentnav-vlm;libcurl4"
      "contents_intentnav-vlm;./usr/lib/intentnav/modules/libintentnav-vlm.so.${VERSION}")
endif()
# The runtime package carries the library only (no headers, no archive).
foreach(leak "include/" "libintentnav.a")
  string(FIND "${contents_libintentnav1}" "${leak}" at)
  if(at GREATER_EQUAL 0)
    message(FATAL_ERROR "libintentnav1 contains ${leak}")
  endif()
endforeach()

set(libdir ${root}/usr/lib)
run("configure consumer against the packages" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/samples/c_consumer
    -B ${WORK_DIR}/consumer -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${root}/usr)
run("build consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run("run consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir} ${WORK_DIR}/consumer/c_consumer)
set(ENV{PKG_CONFIG_PATH} ${libdir}/pkgconfig)
execute_process(COMMAND pkg-config --cflags --libs intentnav-sim intentnav OUTPUT_VARIABLE flags
                OUTPUT_STRIP_TRAILING_WHITESPACE)
separate_arguments(flag_list UNIX_COMMAND "${flags}")
run("build pkg-config consumer" ${CC} -std=c99 -Wall -Werror -DINTENTNAV_CONSUMER_WITH_SIM
    ${SOURCE_DIR}/samples/c_consumer/main.c
    ${flag_list} -o ${WORK_DIR}/c_consumer_pc)
run("run pkg-config consumer" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir} ${WORK_DIR}/c_consumer_pc)
run("packaged intentnav-sim" ${root}/usr/bin/intentnav-sim --help)

# The learned selector from the packages: no libtorch until a navigator asks for it, then the
# module of the staging root (found beside the packaged core, not the build tree's).
run("build module probe" ${CC} -std=c99 -Wall -Werror ${SOURCE_DIR}/tests/install/module_probe.c
    -I${root}/usr/include -L${libdir} -lintentnav -o ${WORK_DIR}/module_probe)
if(WITH_LEARNED)
  run("learned module from the packages" ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir}
      ${WORK_DIR}/module_probe)
  string(FIND "${last_output}" "${root}/usr/lib/intentnav/modules/libintentnav-learned.so" at)
  if(at LESS 0)
    message(FATAL_ERROR "the learned module did not come from the packages: ${last_output}")
  endif()
endif()
# The core package alone: asking for the learned selector is MODULE_NOT_FOUND naming the
# package (an installed core never searches the build tree).
run("dpkg-deb -x libintentnav1 alone" dpkg-deb -x ${WORK_DIR}/debs/libintentnav1_${VERSION}_amd64.deb
    ${WORK_DIR}/core_only)
run("no learned module installed" ${CMAKE_COMMAND} -E env
    LD_LIBRARY_PATH=${WORK_DIR}/core_only/usr/lib ${WORK_DIR}/module_probe missing)

# The Python bindings' tests against the packaged library (not the build tree's).
if(PYTHON3 AND EXISTS ${PYTHON3})
  run("python bindings against the packaged libintentnav" ${CMAKE_COMMAND} -E env
      INTENTNAV_LIBRARY=${libdir}/libintentnav.so.1
      INTENTNAV_SIM_LIBRARY=${libdir}/libintentnav-sim.so.1 PYTHONPATH=${SOURCE_DIR}/bindings/python
      PYTHONDONTWRITEBYTECODE=1 ${PYTHON3} -m unittest discover -s ${SOURCE_DIR}/bindings/python/tests)
endif()
