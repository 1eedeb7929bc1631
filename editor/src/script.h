// penumbra-editor's --script language: one command per line, words separated by blanks, '#'
// starts a comment. The full list and meaning of each command is in docs/EDITOR.md.
#pragma once

#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::editor {

struct ScriptCommand {
  int line = 0;                   // 1-based line in the script file
  std::string name;               // e.g. "rotate-y"
  std::vector<std::string> args;  // the remaining words (camera: the spec as one word)
};

// Reads and checks a whole script before anything runs: unknown commands, wrong argument counts
// and malformed numbers are usage errors naming "FILE:LINE". I/O error when unreadable.
core::Expected<std::vector<ScriptCommand>> loadScript(const std::string& path);
// The same checks on text (label names it in messages).
core::Expected<std::vector<ScriptCommand>> parseScript(const std::string& text,
                                                       const std::string& label);

// Number parsing shared with the executor: the whole word must be a finite number.
bool parseDouble(const std::string& word, double* out);
bool parseInt(const std::string& word, int* out);

}  // namespace penumbra::editor
