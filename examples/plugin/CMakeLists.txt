# An example soro plugin with one component (ExampleLinearDamping).
#
# Inside the soro build tree it uses the soro target directly. Stand-alone, against an installed
# soro (cmake --install build --prefix PREFIX):
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-plugin
cmake_minimum_required(VERSION 3.25)
project(soro_example_plugin LANGUAGES CXX)

if(NOT TARGET soro::soro)
  find_package(soro REQUIRED CONFIG)
  # Simbody-facing code must not be compiled with NDEBUG (Debian's libSimTK is built without it).
  foreach(flags CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_MINSIZEREL)
    string(REGEX REPLACE "(^| )-DNDEBUG( |$)" " " ${flags} "${${flags}}")
  endforeach()
endif()

add_library(soro_example_plugin MODULE ExampleLinearDamping.cpp)
target_compile_features(soro_example_plugin PRIVATE cxx_std_17)
target_link_libraries(soro_example_plugin PRIVATE soro::soro)
