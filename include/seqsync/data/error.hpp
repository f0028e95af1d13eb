// The three kinds of error seqsync reports (BehaviorTree.CPP separates the data's fault from the
// program's the same way), each with its own message and exit code in the CLI:
//   InputError   bad files and data, naming the file, line or field path   exit 2
//   ConfigError  a configuration or usage that cannot work (an option out of range, a config
//                struct that fails its check())                              exit 2
//   MachineError the machine failed (no OpenGL context, a file system error)  exit 1
// The offline stages throw them; the real-time executor never throws (it returns a status).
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

// A configuration or usage error: valid data, but settings that cannot work. what() is the message.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

// A failure of the machine rather than of the input: no OpenGL context, a file that cannot be
// written, a thread that cannot be started. what() says what failed.
class MachineError : public std::runtime_error {
 public:
  explicit MachineError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace seqsync
