// The LMA segmentation methods (private to the authoring library; registered in
// method_registry.cpp).
//   lma-paper — the faithful pipeline of the paper: both arms, the shift ensemble's deviation
//               D(a, b), row/column minima decoder, arms merged [4.2].
//   lma       — our default (DESIGN.md "Where the paper does not carry over"); starts as the
//               paper's pipeline and takes each improvement the evaluation shows to help.
#pragma once

#include <memory>

#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

std::unique_ptr<SegmentationMethod> make_lma_paper_method();  // method_lma.cpp
std::unique_ptr<SegmentationMethod> make_lma_method();        // method_lma.cpp

}  // namespace labanseg
