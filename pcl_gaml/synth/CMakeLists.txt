# pcl_gaml_synth: CPU renderer, procedural categories, MCMS-style dataset generator.
gaml_add_library(pcl_gaml_synth
  SOURCES src/primitives.cpp src/textured_mesh.cpp src/renderer.cpp src/shading.cpp
    src/builder.cpp src/furniture.cpp src/vehicles.cpp src/containers.cpp src/electronics.cpp
    src/categories.cpp src/contact_sheet.cpp src/depth_noise.cpp src/scene_parts.cpp src/scene.cpp
    src/user_meshes.cpp src/dataset_generator.cpp src/mesh_views.cpp
  PUBLIC pcl_gaml_core
  PRIVATE pcl_gaml_parallel pcl_gaml_io pcl_io pcl_common opencv_imgproc opencv_imgcodecs assimp::assimp Threads::Threads)
