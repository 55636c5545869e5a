#pragma once
// SIGINT and SIGTERM ask running jobs to stop: they checkpoint at their next check (every 64
// steps), the database stays consistent, and the command says how to resume. A signal is a
// property of the whole process, so this one flag is process-wide by nature.
#include <atomic>

namespace grainflow {

std::atomic<bool>& stop_requested();
// install the handlers (the second signal of the same kind ends the process at once)
void install_stop_handlers();

}  // namespace grainflow
