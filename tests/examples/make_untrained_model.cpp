// make_untrained_model OUT: writes a freshly initialised GAML model (weights from seed 0), so
// the example programs can be run end to end before the shipped model exists.
#include <iostream>

#include "pcl_gaml/learn/model.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_untrained_model OUT.model\n";
    return 2;
  }
  try {
    pcl_gaml::learn::GamlModel(pcl_gaml::learn::ModelConfig{}, 0).save(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "make_untrained_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
