// Long work called from Python: the GIL released, and Ctrl-C honoured.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>

#include "util/cancel.h"

namespace felt::python {

namespace py = pybind11;

// While it lives, the GIL is released and, on Python's main thread, SIGINT sets a flag
// that FELT's parallel loops and script statements poll (util/cancel.h): the work stops
// with felt::Cancelled, which the module raises as KeyboardInterrupt. (Python's own
// handler would only run once the call returned, minutes later.) Made with the GIL held.
class Unlocked {
 public:
  explicit Unlocked(double seconds = 0);
  ~Unlocked();
  Unlocked(const Unlocked&) = delete;
  Unlocked& operator=(const Unlocked&) = delete;

  // Ctrl-C came during the work (for callers that catch its failure themselves).
  bool interrupted() const;

 private:
  bool handles_sigint_;
  std::optional<CancelScope> scope_;
  std::optional<py::gil_scoped_release> release_;
};

// Raises KeyboardInterrupt in Python (for a failure caught while Unlocked said interrupted).
[[noreturn]] void raise_keyboard_interrupt();

}  // namespace felt::python
