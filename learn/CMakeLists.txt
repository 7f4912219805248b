# pcl_gaml_learn: the learned stages on LibTorch. Torch is a PRIVATE dependency: no public
# header includes it, so users of the library compile without its (slow) headers.
gaml_add_library(pcl_gaml_learn
  SOURCES src/networks.cpp src/seed_tensors.cpp src/model.cpp src/trainer.cpp
          src/container.cpp src/config_json.cpp src/embedding.cpp src/frame_seeds.cpp src/episode_sampler.cpp
          src/runtime.cpp src/heap_reserve.cpp src/onednn_linear.cpp src/learned_feature.cpp
  PUBLIC pcl_gaml_core pcl_gaml_parallel pcl_gaml_filters pcl_gaml_io pcl_features
  PRIVATE ${TORCH_LIBRARIES} DNNL::dnnl nlohmann_json::nlohmann_json)
# LibTorch's headers trip -Wpedantic/-Wextra; they are system headers for us.
target_include_directories(pcl_gaml_learn SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
