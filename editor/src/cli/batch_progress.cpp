#include "batch_progress.h"

#include <string>

namespace labanseg::cli {

namespace {

std::string duration_text(double seconds) {
  char text[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

}  // namespace

BatchProgressPrinter::BatchProgressPrinter(std::size_t total, bool terminal, std::FILE* out)
    : total_(total), terminal_(terminal), out_(out), start_(std::chrono::steady_clock::now()) {}

void BatchProgressPrinter::take_finished(const BatchRow& row, std::size_t finished) {
  if (!row.reused) ++redone_;
  if (terminal_) {
    if (!row.ok) std::fprintf(out_, "\r\033[Kfailed: %s: %s\n", row.take.c_str(), row.error.c_str());
    draw_bar(finished);
    return;
  }
  if (!row.ok) {
    std::fprintf(out_, "[%zu/%zu] %s: failed: %s\n", finished, total_, row.take.c_str(), row.error.c_str());
  } else if (row.reused) {
    std::fprintf(out_, "[%zu/%zu] %s: up to date (%d segment(s))\n", finished, total_, row.take.c_str(), row.segments);
  } else {
    std::fprintf(out_, "[%zu/%zu] %s: %d segment(s), %.1f s of %s in %.2f s\n", finished, total_, row.take.c_str(),
                 row.segments, row.duration_s, row.format.c_str(), row.seconds);
  }
  std::fflush(out_);
}

void BatchProgressPrinter::draw_bar(std::size_t finished) {
  constexpr int kWidth = 30;
  const double fraction = total_ == 0 ? 1.0 : static_cast<double>(finished) / static_cast<double>(total_);
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::string rate = "--", eta = "--";
  if (redone_ > 0 && elapsed > 0.0) {
    const double per_minute = 60.0 * static_cast<double>(redone_) / elapsed;
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", per_minute);
    rate = text;
    eta = duration_text(static_cast<double>(total_ - finished) * elapsed / static_cast<double>(redone_));
  }
  std::fprintf(out_, "\r\033[K[%s] %zu/%zu takes  %s takes/min  ETA %s", bar.c_str(), finished, total_, rate.c_str(),
               eta.c_str());
  std::fflush(out_);
}

void BatchProgressPrinter::finish() {
  if (terminal_) std::fprintf(out_, "\n");
}

}  // namespace labanseg::cli
