add_executable(soro_app main.cpp)
set_target_properties(soro_app PROPERTIES OUTPUT_NAME soro)
target_link_libraries(soro_app PRIVATE soro CLI11::CLI11)
install(TARGETS soro_app RUNTIME DESTINATION bin)
