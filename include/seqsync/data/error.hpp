// Errors of bad input, naming the file and line where they were found.
// The offline stages throw InputError; the real-time executor never throws (it returns a status).
#pragma once

#include <stdexcept>
#include <string>

namespace seqsync {

// Bad input: a file that cannot be read or does not follow its format.
// what() is "FILE:LINE: message", or "FILE: message" when line is 0.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

}  // namespace seqsync
