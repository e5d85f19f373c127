// Factories of the baseline methods and floors (docs/baselines.md), used by the registry.
// Private to the authoring library.
#pragma once

#include <memory>

#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

std::unique_ptr<SegmentationMethod> make_velocity_method();  // method_velocity.cpp
std::unique_ptr<SegmentationMethod> make_kcs_method();       // method_kcs.cpp
std::unique_ptr<SegmentationMethod> make_pca_method();       // method_pca.cpp
std::unique_ptr<SegmentationMethod> make_grid_method();      // method_grid.cpp
std::unique_ptr<SegmentationMethod> make_random_method();    // method_random.cpp

}  // namespace labanseg
