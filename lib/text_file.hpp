// A text output (a report) written whole or not at all (WholeOutput), every write and the close
// checked.
#pragma once

#include <string>

namespace gs {

/// Writes `text` to `path` ("-": stdout). The file appears under its name only complete; a
/// failure (a full disk, a read-only directory, a target that is not a regular file) throws
/// InputError naming the path and the reason, and leaves what was there before untouched.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace gs
