# The soro library: one shared library assembled from one folder per layer (design.md):
#   core/       scene description, XML reader, diagnostics, attributes, components, registry, links
#   multibody/  Simbody host: rigid bodies, joints, forces, prescribed motion
#   solver/     the sample loop (Simulation) that advances the Simbody system and the soft bodies
#   control/    controllers (observer-based closed and open loop) and their goals
#   sweep/      design-variant sweeps: sweep files, design metrics, durable results
#   io/         outputs (WriteState, exporters)
#   mesh/       mesh readers (Gmsh, VTK legacy, VTK XML, surface meshes via assimp)  [numerics]
#   fem/        tetrahedral force fields and the CHOLMOD sparse solver                 [numerics]
#   view/       the browser viewer: the run's recording and the self-contained HTML page
#   app/        the `soro` command
#   python/     the `soro` Python package (pybind11)
include(GNUInstallDirs)
add_library(soro SHARED)
add_library(soro::soro ALIAS soro)
set_target_properties(soro PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# Numerics layers (mesh/, fem/) are static libraries of their own, built WITH NDEBUG because they
# include no Simbody header (see the NDEBUG trap in the top-level CMakeLists.txt). They are linked
# into the soro shared library and can be tested on their own.
function(soro_numerics_library name)
  add_library(${name} STATIC ${ARGN})
  target_compile_definitions(${name} PRIVATE NDEBUG)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/plugin>)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen)
  # Whole archive: everything in it is part of libsoro's API (tests and plugins call it directly).
  target_link_libraries(soro PRIVATE "$<BUILD_INTERFACE:$<LINK_LIBRARY:WHOLE_ARCHIVE,${name}>>")
endfunction()

target_include_directories(soro PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include/soro>)
target_link_libraries(soro
  PUBLIC ${Simbody_LIBRARIES} Eigen3::Eigen
  PRIVATE pugixml::pugixml assimp::assimp ZLIB::ZLIB $<BUILD_INTERFACE:soro_cholmod> ${CMAKE_DL_LIBS}
          Threads::Threads)
target_include_directories(soro SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
target_compile_options(soro PRIVATE -Wall -Wextra)
# Simbody's and Eigen's headers are most of the compile time of every translation unit (<Simbody.h>
# alone takes about 4 s of CPU): compiled once for the library. Never for the numerics libraries
# (NDEBUG, no Simbody).
target_precompile_headers(soro PRIVATE core/Simbody.h <Eigen/Core> <Eigen/Sparse>)

configure_file(core/Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/Version.h @ONLY)

foreach(layer core multibody softbody solver constraint control sweep io view mesh fem)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

target_sources(soro PRIVATE registerBuiltinComponents.cpp)

add_subdirectory(app)
add_subdirectory(python)

# Install tree with an exported CMake config so that plugins can `find_package(soro)`.
include(CMakePackageConfigHelpers)
install(TARGETS soro EXPORT soroTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION include/soro
        FILES_MATCHING PATTERN "*.h" PATTERN "app" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/core/Version.h DESTINATION include/soro/core)
install(EXPORT soroTargets NAMESPACE soro:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/soro)
configure_package_config_file(soroConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/soroConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/soro)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/soroConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/soroConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/soroConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/soro)
