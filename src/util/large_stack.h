// Runs deeply recursive passes on a thread with a large stack.
#pragma once

#include <functional>

namespace felt {

// Calls `fn` on a fresh thread with a stack of `bytes` (reserved, committed only as
// touched) and rethrows whatever it throws. Graph passes recurse once per nesting
// level, and a 100000-step gridless advection chain is that deep.
void run_with_stack(size_t bytes, const std::function<void()>& fn);

}  // namespace felt
