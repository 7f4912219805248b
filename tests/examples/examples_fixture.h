#pragma once
// A tiny generated BOP dataset in LineMOD's layout (scene_id = obj_id, a train and a test
// split with the same objects) and an untrained model, shared by the example tests.
#include <filesystem>
#include <string>
#include <unistd.h>

#include "pcl_gaml/learn/model.h"
#include "pcl_gaml/synth/dataset_generator.h"

namespace gaml_examples::testing {

namespace fs = std::filesystem;

struct ExampleData {
  std::string root;   ///< BOP root with models/, train/, test/
  std::string model;  ///< untrained model file
  std::string tmp;    ///< scratch folder of this process
  int images_per_object = 5;
};

/// Removes the scratch folder when the test process exits.
struct ScratchCleanup {
  std::string dir;
  ~ScratchCleanup() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

/// Generates the data once per process (2 objects: 1 mug, 2 laptop).
inline const ExampleData& exampleData() {
  static const ExampleData data = [] {
    ExampleData d;
    d.tmp = (fs::temp_directory_path() / ("gaml_examples_test_" + std::to_string(::getpid()))).string();
    fs::remove_all(d.tmp);
    static ScratchCleanup cleanup{d.tmp};
    d.root = d.tmp + "/lm";
    pcl_gaml::synth::DatasetConfig c;
    c.out = d.root;
    c.scene.preset = pcl_gaml::synth::Preset::Toy;
    c.categories = {"mug", "laptop"};
    c.objects_per_category = 1;
    c.images_per_object = d.images_per_object;
    c.split = "test";
    c.seed = 3;
    c.threads = 1;
    pcl_gaml::synth::DatasetGenerator(c).run();
    // LineMOD has the same objects in both splits; the generator seeds objects by split, so
    // the train split is a copy of the test split (the protocol code cannot tell).
    fs::copy(d.root + "/test", d.root + "/train", fs::copy_options::recursive);
    d.model = d.tmp + "/untrained.model";
    pcl_gaml::learn::GamlModel(pcl_gaml::learn::ModelConfig{}, 0).save(d.model);
    return d;
  }();
  return data;
}

}  // namespace gaml_examples::testing
