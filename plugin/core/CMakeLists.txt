target_sources(soro PRIVATE
  Attribute.cpp
  Component.cpp
  ComponentDocs.cpp
  Diagnostics.cpp
  ElementReader.cpp
  Plugin.cpp
  Registry.cpp
  Scene.cpp
  SceneDescription.cpp
  SystemBuilder.cpp
  XmlReader.cpp
  registerComponents.cpp
)
