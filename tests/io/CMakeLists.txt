soro_add_test(io_tests test_vtk_exporter.cpp test_write_state.cpp test_grid_mesh.cpp)
target_link_libraries(io_tests PRIVATE pugixml::pugixml)
