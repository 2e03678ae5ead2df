soro_add_numerics_test(mesh_tests soro_mesh
  MeshReaderTest.cpp
)
