// The stream segmenter's benchmark cases of `labanseg bench` (bench_cases.cpp runs them).
#pragma once

#include <functional>
#include <string>

namespace labanseg::cli {

// stream_push_30hz, stream_push_120hz, stream_characters: the cost of StreamSegmenter::push()
// + poll() per input frame for one character (median, p99, max) and how many characters one
// core keeps in real time at 30 Hz, on the sample take (30 Hz) and CMU 86_01 (120 Hz, when
// `data_dir` has it). Uses the trained default model, else a synthetic one with the paper's
// sizes.
void bench_stream(const std::function<bool(const char*)>& wanted, const std::string& data_dir);

}  // namespace labanseg::cli
