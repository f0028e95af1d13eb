// SIGINT and SIGTERM in the command-line tool: an interrupted command removes the temporary
// siblings of the outputs it was writing and exits 130 (SIGINT) or 143 (SIGTERM), so nothing
// half-written and nothing hidden is left behind. A command that can stop early with something to
// show (eval: the trials it finished) opens a CooperativeInterrupt: the first signal then only sets
// interrupt_requested(), which it polls; a second signal ends the run at once.
// The library itself installs nothing: only install_interrupt_handling() (the CLI's main) does.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace seqsync {

// Blocks SIGINT and SIGTERM in the calling thread (and so in every thread it starts later) and
// starts the thread that waits for them. Call once, first thing in main, before any thread starts.
void install_interrupt_handling();

// Temporary outputs being written: removed (recursively) on an interrupt. Register a path before
// creating it, unregister it once it is renamed into place or removed.
void register_temporary(const std::filesystem::path& path);
void unregister_temporary(const std::filesystem::path& path);

// While one lives, the first SIGINT or SIGTERM only sets interrupt_requested().
class CooperativeInterrupt {
 public:
  CooperativeInterrupt();
  ~CooperativeInterrupt();
  CooperativeInterrupt(const CooperativeInterrupt&) = delete;
  CooperativeInterrupt& operator=(const CooperativeInterrupt&) = delete;
};
bool interrupt_requested();
int interrupt_signal();  // the signal that requested it (SIGINT, SIGTERM), 0 if none

// Thrown by a cooperative command once it has saved what it finished: the CLI reports `what` and
// exits 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

}  // namespace seqsync
