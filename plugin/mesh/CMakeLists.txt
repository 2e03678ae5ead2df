# soro_mesh: the mesh readers (numerics layer, no Simbody header; see docs/meshes.md).
soro_numerics_library(soro_mesh
  Cursor.cpp
  Scalars.cpp
  MeshBuilder.cpp
  VtkCells.cpp
  GmshReader.cpp
  VtkLegacyReader.cpp
  VtkXmlReader.cpp
  SurfaceReader.cpp
  MeshReader.cpp
)
target_link_libraries(soro_mesh PRIVATE pugixml::pugixml ZLIB::ZLIB assimp::assimp)
