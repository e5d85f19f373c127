// labanseg_model_*: loading the Effort model from a file or from memory.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "api_internal.h"

using namespace labanseg;
using namespace labanseg::plugin;

namespace {

// Loads `size` bytes into a new model handle; `source` names them in messages.
labanseg_status load_model(const char* function, const std::string& source,
                           const std::uint8_t* bytes, std::size_t size, labanseg_model* out) {
  auto model = std::make_shared<EffortModel>();
  std::string message;
  Status s = EffortModel::load(Span<const std::uint8_t>(bytes, size), *model, &message);
  if (s == Status::kOk) s = model->check_feature_bank(&message);
  if (s != Status::kOk) {
    return fail(function, to_c_status(s), "%s: %s", source.c_str(), message.c_str());
  }
  out->id = add_handle(HandleKind::kModel, std::move(model));
  return LABANSEG_OK;
}

}  // namespace

extern "C" {

labanseg_status labanseg_model_load_file(const char* path, labanseg_model* out) {
  static const char* const fn = "labanseg_model_load_file";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    out->id = 0;
    if (path == nullptr || *path == '\0')
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "path is NULL or empty");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path, "rb"), &std::fclose);
    if (!file)
      return fail(fn, LABANSEG_ERROR_IO, "%s: cannot open (%s)", path, std::strerror(errno));
    std::vector<std::uint8_t> bytes;
    std::uint8_t chunk[65536];
    for (;;) {
      const std::size_t n = std::fread(chunk, 1, sizeof chunk, file.get());
      if (n == 0) break;
      if (bytes.size() + n > LABANSEG_MAX_MODEL_BYTES) {
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                    "%s: larger than %u bytes: not a model file", path, LABANSEG_MAX_MODEL_BYTES);
      }
      bytes.insert(bytes.end(), chunk, chunk + n);
    }
    if (std::ferror(file.get())) return fail(fn, LABANSEG_ERROR_IO, "%s: read error", path);
    return load_model(fn, path, bytes.data(), bytes.size(), out);
  });
}

labanseg_status labanseg_model_load_memory(const void* bytes, size_t size, labanseg_model* out) {
  static const char* const fn = "labanseg_model_load_memory";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    out->id = 0;
    if (bytes == nullptr && size > 0)
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "bytes is NULL");
    if (size > LABANSEG_MAX_MODEL_BYTES) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "size %zu is larger than %u bytes: not a model", size, LABANSEG_MAX_MODEL_BYTES);
    }
    return load_model(fn, "memory", static_cast<const std::uint8_t*>(bytes), size, out);
  });
}

labanseg_status labanseg_model_description(labanseg_model model, char* buffer, size_t capacity,
                                           size_t* out_length) {
  static const char* const fn = "labanseg_model_description";
  return guarded(fn, [&]() -> labanseg_status {
    if (buffer == nullptr && capacity > 0)
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "buffer is NULL");
    const auto m = find_as<const EffortModel>(fn, "model", HandleKind::kModel, model.id);
    if (!m) return LABANSEG_ERROR_INVALID_HANDLE;
    const std::string& text = m->description();
    if (out_length != nullptr) *out_length = text.size();
    if (capacity == 0) {
      return text.empty() ? LABANSEG_OK
                          : fail(fn, LABANSEG_ERROR_BUFFER_TOO_SMALL, "needs %zu bytes, got 0",
                                 text.size() + 1);
    }
    const std::size_t n = text.size() < capacity ? text.size() : capacity - 1;
    std::memcpy(buffer, text.data(), n);
    buffer[n] = '\0';
    if (n < text.size()) {
      return fail(fn, LABANSEG_ERROR_BUFFER_TOO_SMALL, "needs %zu bytes, got %zu", text.size() + 1,
                  capacity);
    }
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_model_free(labanseg_model model) {
  return remove_handle("labanseg_model_free", HandleKind::kModel, model.id);
}

}  // extern "C"
