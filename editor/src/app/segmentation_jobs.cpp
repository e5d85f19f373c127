// SegmentationJobs (editor_panels.h): one worker thread running compute_proposals; the newest
// request wins and cancels the one running.
#include <chrono>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "labanseg/editor_panels.h"

namespace labanseg {
namespace {

// Runs `work` on a thread of its own at a lower priority (nice + 10 on Linux; the threads it
// starts inherit it) and waits for it: idle-time work takes what drawing frames leave.
void run_below_frames(const std::function<void()>& work) {
#if defined(__linux__)
  std::thread low([&work] {
    (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);  // advice: failure is harmless
    work();
  });
  low.join();
#else
  work();
#endif
}

}  // namespace

SegmentationJobs::SegmentationJobs() : worker_([this] { run(); }) {}

SegmentationJobs::~SegmentationJobs() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void SegmentationJobs::request(std::shared_ptr<const LoadedTake> take,
                               std::shared_ptr<const EffortModel> model, const std::string& method,
                               const MethodParams& params, std::uint64_t generation) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = Request{std::move(take), std::move(model), method, params, generation};
    has_request_ = true;
    if (running_ || warming_) cancel_ = true;
  }
  wake_.notify_all();
}

bool SegmentationJobs::poll(Result& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_.empty()) return false;
  out = std::move(done_.front());
  done_.erase(done_.begin());
  taken_frame_ = frames_;
  return true;
}

void SegmentationJobs::begin_frame() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_;
  }
  wake_.notify_all();
}

std::uint64_t SegmentationJobs::warm_ups_started() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warm_ups_;
}

bool SegmentationJobs::warming() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warming_;
}

bool SegmentationJobs::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ || has_request_;
}

std::string SegmentationJobs::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stage_;
}

bool SegmentationJobs::wait_idle(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (busy()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

void SegmentationJobs::set_on_job_end(std::function<void()> fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  on_job_end_ = std::move(fn);
}

void SegmentationJobs::run() {
  for (;;) {
    Request req;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return quit_ || has_request_; });
      if (quit_) return;
      req = std::move(pending_);
      has_request_ = false;
      running_ = true;
      cancel_ = false;
      stage_ = "starting";
    }
    progress_ = 0.f;
    Result r;
    r.generation = req.generation;
    try {
      r.set = compute_proposals(
          *req.take, req.model.get(), req.method, req.params,
          [this](float f, const char* stage) {
            progress_ = f;
            std::lock_guard<std::mutex> lock(mutex_);
            stage_ = stage;
          },
          &cancel_);
      r.set.generation = req.generation;
      r.ok = true;
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    std::function<void()> on_end;
    bool idle = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_ = false;
      // A cancelled job's (empty) result is dropped: a newer request is queued.
      const bool delivered = (!cancel_ || !r.ok) && !has_request_;
      idle = delivered && r.ok;
      if (delivered) done_.push_back(std::move(r));
      on_end = on_job_end_;
      warming_ = idle;
    }
    if (on_end) on_end();
    // Nothing queued: the next slider step's work, until a request cancels it. It waits until
    // the result was taken and the host began two more frames: taken before the frame's
    // begin_frame(), that frame draws it; taken after, the next one does.
    if (idle) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return quit_ || has_request_ || (done_.empty() && frames_ >= taken_frame_ + 2); });
        if (quit_ || has_request_) {
          warming_ = false;
          continue;
        }
        ++warm_ups_;
      }
      run_below_frames([&] {
        try {
          warm_proposals(*req.take, req.model.get(), req.method, req.params, &cancel_);
        } catch (const std::exception&) {
          // The job itself succeeded on the same input; a warm-up that fails only leaves work for later.
        }
      });
      std::lock_guard<std::mutex> lock(mutex_);
      warming_ = false;
    }
  }
}

}  // namespace labanseg
