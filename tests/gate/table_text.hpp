#pragma once
// Reading back the tables the gate's tests write.
#include <sstream>
#include <string>
#include <vector>

namespace advroad::testing {

// The lines of a text, without their line breaks.
inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace advroad::testing
