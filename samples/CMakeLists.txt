# The embodiment samples, built against an installed SDK the way a vendor builds firmware
# (the SDK installs this folder to <prefix>/share/intentnav/samples):
#   cmake -S <prefix>/share/intentnav/samples -B build-samples -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-samples
# Each sample folder is also a project of its own, to copy out and build alone. CI builds
# this folder from a staging install (ctest samples_build_against_install).
cmake_minimum_required(VERSION 3.16)
project(intentnav_samples C)
find_package(IntentNav 1.0 REQUIRED COMPONENTS sim)
add_subdirectory(c_consumer)
add_subdirectory(wheeled_can)
