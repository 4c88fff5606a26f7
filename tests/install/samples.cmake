# Installs the SDK into a staging prefix and builds the samples the way a vendor does: from
# the installed copy of their sources (<prefix>/share/intentnav/samples), against the
# installed headers and libraries only. The sample_* tests then run the binaries.
# Usage: cmake -DBUILD_DIR= -DWORK_DIR= -DCC= -DGENERATOR= -P samples.cmake
set(staging ${WORK_DIR}/staging)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${staging})
if(NOT EXISTS ${staging}/share/intentnav/samples/CMakeLists.txt)
  message(FATAL_ERROR "the samples' sources are not installed (share/intentnav/samples)")
endif()
# Nothing from the source tree may be needed: the installed copy is configured, and only
# the staging prefix is searched.
run("configure the installed samples" ${CMAKE_COMMAND} -S ${staging}/share/intentnav/samples
    -B ${build} -G ${GENERATOR} -DCMAKE_C_COMPILER=${CC} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${staging} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run("build the installed samples" ${CMAKE_COMMAND} --build ${build})
