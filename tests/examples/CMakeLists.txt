foreach(kind 1 2 3)
  add_library(soro_bad_plugin_${kind} MODULE bad_plugins.cpp)
  target_compile_definitions(soro_bad_plugin_${kind} PRIVATE BAD_PLUGIN_KIND=${kind})
  target_link_libraries(soro_bad_plugin_${kind} PRIVATE soro::soro)
endforeach()

soro_add_test(plugin_tests test_plugins.cpp)
add_dependencies(plugin_tests soro_example_plugin soro_bad_plugin_1 soro_bad_plugin_2 soro_bad_plugin_3)

# find_package(soro) from an install tree: install, build the example plugin out of tree, load it.
add_test(NAME InstallTree.ExamplePluginBuildsAgainstInstalledSoro
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_tree_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(InstallTree.ExamplePluginBuildsAgainstInstalledSoro PROPERTIES TIMEOUT 300)

# The example controller plugin: its scene, its law, and a scene without its RequiredPlugin.
soro_add_test(controller_plugin_tests test_controller_plugin.cpp ${PROJECT_SOURCE_DIR}/examples/controller_plugin/PIEffectorController.cpp)
add_dependencies(controller_plugin_tests soro_pi_controller)
