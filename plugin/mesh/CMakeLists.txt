# soro_mesh: the mesh readers (numerics layer, no Simbody header; see docs/meshes.md) and the
# convex hull of a point cloud (Qhull, reentrant qhull_r).
soro_numerics_library(soro_mesh
  Cursor.cpp
  Scalars.cpp
  MeshBuilder.cpp
  VtkCells.cpp
  GmshReader.cpp
  VtkLegacyReader.cpp
  VtkXmlReader.cpp
  SurfaceReader.cpp
  PlyReader.cpp
  ObjReader.cpp
  MeshReader.cpp
  ConvexHull.cpp
)
target_link_libraries(soro_mesh PRIVATE pugixml::pugixml ZLIB::ZLIB assimp::assimp Qhull::qhull_r)
