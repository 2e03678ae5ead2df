add_executable(soro_app main.cpp PaperExperiment.cpp)
# soro experiment paper: the scenes of this source tree and the figure script (Debian's python3
# with python3-matplotlib).
target_compile_definitions(soro_app PRIVATE
  SORO_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  SORO_PLOT_PAPER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_paper.py")
set_target_properties(soro_app PROPERTIES OUTPUT_NAME soro)
target_link_libraries(soro_app PRIVATE soro CLI11::CLI11)
install(TARGETS soro_app RUNTIME DESTINATION bin)
