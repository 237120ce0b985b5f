// The built-in demo job: an image slice of a procedural field with exact normals.
#pragma once

#include <string>

namespace felt {

struct DemoOptions {
  std::string output = "felt-demo.png";
  int width = 640;
  int height = 480;
};

// Renders a z = 0 slice through the pyroclastic sphere R - |x| + |FS(x/|x|)| (ch. 3.3.1):
// inside, shaded by its exact gradient; outside, banded by the level-set value.
void run_demo(const DemoOptions& options);

}  // namespace felt
