// An in-app file browser (ImGui window): folders first, files filtered by extension, a path
// field, Open/Save and Cancel. One dialog at a time; the caller reads the chosen path.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace labanseg {

class FileBrowser {
 public:
  enum class Mode { kOpen, kSave };

  // Shows the browser starting in `folder` (the current folder when empty). `extensions`
  // filter the files shown (lower case, with the dot: ".bvh"); empty shows every file.
  // `purpose` is remembered so the caller knows what the path is for ("open", "save", ...).
  void open(Mode mode, const std::string& title, const std::string& purpose,
            std::vector<std::string> extensions, const std::string& folder = "",
            const std::string& file_name = "");
  bool is_open() const { return open_; }
  const std::string& purpose() const { return purpose_; }

  // Draws the browser when open; returns true once when the user chose a path (`out`).
  bool draw(std::string& out);

 private:
  void list(const std::string& folder);

  bool open_ = false, just_opened_ = false;
  Mode mode_ = Mode::kOpen;
  std::string title_, purpose_, folder_, error_;
  std::vector<std::string> extensions_;
  struct Entry {
    std::string name;
    bool folder = false;
  };
  std::vector<Entry> entries_;
  std::array<char, 512> name_{};
  int selected_ = -1;
};

}  // namespace labanseg
