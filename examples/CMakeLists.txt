# Examples of embedding soro: a plugin with one component, built against the soro library.
add_subdirectory(plugin)
