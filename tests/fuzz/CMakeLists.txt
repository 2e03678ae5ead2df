# libFuzzer targets, one per reader (docs/robustness.md), built in the checking build only
# (clang, SORO_BUILD_FUZZERS, with SORO_SANITIZE=address,undefined). For each target ctest runs
#   fuzz.<target>.regressions  every committed input of regressions/<target>/ once (findings fixed)
#   fuzz.<target>.run          a short fuzzing run from the seed corpus into an emptied corpus:
#                              a fixed number of executions from a fixed seed, so that every
#                              machine runs the same inputs (about 30 s here), capped at
#                              SORO_FUZZ_SECONDS
# The seed corpora and the scene dictionary are written by fuzz_seed_corpus (fixture fuzz.seeds).
set(SORO_FUZZ_SECONDS 120 CACHE STRING "Seconds at most of fuzzing per target in the test suite")
set(SORO_FUZZ_TIMEOUT 5 CACHE STRING "Seconds after which one input is a finding, in the test suite")
set(SORO_FUZZ_RUNS_SCALE 1 CACHE STRING "Multiplies the executions of each target's run in the test suite")

set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR})
set(fuzz_scene_path ${fuzz_dir}/input/scene.xml)

function(soro_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;DEFINITIONS;LIBRARIES" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINITIONS})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBRARIES})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

soro_add_fuzzer(gmsh SOURCES fuzz_mesh.cpp DEFINITIONS SORO_FUZZ_GMSH LIBRARIES soro_mesh)
soro_add_fuzzer(vtk_legacy SOURCES fuzz_mesh.cpp DEFINITIONS SORO_FUZZ_VTK_LEGACY LIBRARIES soro_mesh)
soro_add_fuzzer(vtk_xml SOURCES fuzz_mesh.cpp DEFINITIONS SORO_FUZZ_VTK_XML LIBRARIES soro_mesh)
soro_add_fuzzer(surface SOURCES fuzz_mesh.cpp DEFINITIONS SORO_FUZZ_SURFACE LIBRARIES soro_mesh)
soro_add_fuzzer(scene SOURCES fuzz_scene.cpp DEFINITIONS SORO_FUZZ_SCENE_PATH="${fuzz_scene_path}"
  LIBRARIES soro::soro)
soro_add_fuzzer(sweep SOURCES fuzz_sweep.cpp DEFINITIONS SORO_FUZZ_SWEEP_PATH="${fuzz_dir}/input/sweep.xml"
  LIBRARIES soro::soro)

add_executable(fuzz_seed_corpus make_seed_corpus.cpp)
target_link_libraries(fuzz_seed_corpus PRIVATE soro::soro pugixml::pugixml ZLIB::ZLIB)
add_test(NAME fuzz.seeds COMMAND fuzz_seed_corpus ${PROJECT_SOURCE_DIR} ${fuzz_dir}/seeds)
set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)

set(fuzz_dictionary_gmsh ${CMAKE_CURRENT_SOURCE_DIR}/dict/gmsh.dict)
set(fuzz_dictionary_vtk_legacy ${CMAKE_CURRENT_SOURCE_DIR}/dict/vtk_legacy.dict)
set(fuzz_dictionary_vtk_xml ${CMAKE_CURRENT_SOURCE_DIR}/dict/vtk_xml.dict)
set(fuzz_dictionary_scene ${fuzz_dir}/seeds/scene.dict)
set(fuzz_dictionary_sweep ${CMAKE_CURRENT_SOURCE_DIR}/dict/sweep.dict)

# Executions of each target's run in the test suite: 20 to 30 s each on this 2-core machine, two at a
# time (measured rates: vtk_legacy 30k/s, vtk_xml 21k/s, gmsh 14k/s, sweep 8k/s, scene 1.6k/s, surface
# 250/s, assimp being slow).
set(fuzz_runs_gmsh 300000)
set(fuzz_runs_vtk_legacy 600000)
set(fuzz_runs_vtk_xml 450000)
set(fuzz_runs_surface 200000)
set(fuzz_runs_scene 30000)
set(fuzz_runs_sweep 200000)

foreach(target gmsh vtk_legacy vtk_xml surface scene sweep)
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  file(GLOB inputs ${regressions}/*)
  if(inputs)
    # -timeout: an input that once hung fails here instead of running for libFuzzer's 20 minutes.
    add_test(NAME fuzz.${target}.regressions COMMAND fuzz_${target} -runs=0 -timeout=${SORO_FUZZ_TIMEOUT} ${regressions})
    set_tests_properties(fuzz.${target}.regressions PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  file(MAKE_DIRECTORY ${fuzz_dir}/artifacts)
  set(dictionary "")
  if(DEFINED fuzz_dictionary_${target})
    set(dictionary -dict=${fuzz_dictionary_${target}})
  endif()
  math(EXPR runs "${fuzz_runs_${target}} * ${SORO_FUZZ_RUNS_SCALE}")
  set(corpus ${fuzz_dir}/ci-corpus/${target})
  add_test(NAME fuzz.${target}.run
    COMMAND sh -c "rm -rf '${corpus}' && mkdir -p '${corpus}' && exec \"$0\" \"$@\""
            $<TARGET_FILE:fuzz_${target}> -seed=1 -runs=${runs} -max_total_time=${SORO_FUZZ_SECONDS}
            -timeout=${SORO_FUZZ_TIMEOUT} -rss_limit_mb=2048 ${dictionary}
            -artifact_prefix=${fuzz_dir}/artifacts/${target}- -print_final_stats=1 ${corpus} ${fuzz_dir}/seeds/${target})
  set_tests_properties(fuzz.${target}.run PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS fuzz
    TIMEOUT 600 ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_THREAD_LIMIT=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()
