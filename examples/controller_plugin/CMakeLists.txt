# An example controller plugin: PIEffectorController (a PI controller on the effector error
# through J^+), written against the Controller / ControlLaw interface of plugin/control/Controller.h.
#
# Inside the soro build tree it uses the soro target directly and the library lands in build/lib,
# where pi_beam.xml's RequiredPlugin path points. Stand-alone, against an installed soro
# (cmake --install build --prefix PREFIX):
#   cmake -S examples/controller_plugin -B build-pi -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-pi
#   soro run examples/controller_plugin/pi_beam.xml --set soro_pi_controller.path=$PWD/build-pi/libsoro_pi_controller.so
cmake_minimum_required(VERSION 3.25)
project(soro_pi_controller LANGUAGES CXX)

if(NOT TARGET soro::soro)
  find_package(soro REQUIRED CONFIG)
  # Simbody-facing code must not be compiled with NDEBUG (Debian's libSimTK is built without it).
  foreach(flags CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_MINSIZEREL)
    string(REGEX REPLACE "(^| )-DNDEBUG( |$)" " " ${flags} "${${flags}}")
  endforeach()
endif()

add_library(soro_pi_controller MODULE PIEffectorController.cpp)
target_compile_features(soro_pi_controller PRIVATE cxx_std_17)
target_link_libraries(soro_pi_controller PRIVATE soro::soro)
