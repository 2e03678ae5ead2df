# Examples of embedding soro: plugins built against the soro library.
add_subdirectory(plugin)
# A controller plugin (PIEffectorController), loaded by examples/controller_plugin/pi_beam.xml.
add_subdirectory(controller_plugin)
