add_executable(soro_app main.cpp PaperExperiment.cpp SweepCommand.cpp)
# soro sweep under mpirun (OpenMPI from Debian: openmpi-bin, libopenmpi-dev).
find_package(MPI REQUIRED COMPONENTS C)
# soro experiment paper: the scenes of this source tree and the figure script (Debian's python3
# with python3-matplotlib).
target_compile_definitions(soro_app PRIVATE
  OMPI_SKIP_MPICXX=1  # the C API only (no deprecated MPI C++ bindings)
  SORO_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  SORO_PLOT_PAPER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_paper.py"
  SORO_PLOT_SWEEP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep.py"
  SORO_VIEWER_ASSETS_DIR="${SORO_VIEWER_ASSETS_DIR}"
  SORO_VIEWER_ASSETS_FROM_BIN="${SORO_VIEWER_ASSETS_FROM_BIN}")
set_target_properties(soro_app PROPERTIES OUTPUT_NAME soro)
target_link_libraries(soro_app PRIVATE soro CLI11::CLI11 MPI::MPI_C nlohmann_json::nlohmann_json)
install(TARGETS soro_app RUNTIME DESTINATION bin)
