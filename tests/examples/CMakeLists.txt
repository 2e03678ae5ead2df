foreach(kind 1 2 3)
  add_library(soro_bad_plugin_${kind} MODULE bad_plugins.cpp)
  target_compile_definitions(soro_bad_plugin_${kind} PRIVATE BAD_PLUGIN_KIND=${kind})
  target_link_libraries(soro_bad_plugin_${kind} PRIVATE soro::soro)
endforeach()

soro_add_test(plugin_tests test_plugins.cpp)
add_dependencies(plugin_tests soro_example_plugin soro_bad_plugin_1 soro_bad_plugin_2 soro_bad_plugin_3)
