// The project's synthetic sample take (assets/takes/sample.bvh) as the editor loads it, loaded
// once per test process and shared by the document suites.
#pragma once

#include <memory>

#include "labanseg/authoring/document/editor_document.h"
#include "test_data.h"

namespace labanseg::test {

inline std::shared_ptr<const LoadedTake> sample_editor_take() {
  static const std::shared_ptr<const LoadedTake> take =
      load_take_for_editor(source_path("assets/takes/sample.bvh"));
  return take;
}

}  // namespace labanseg::test
