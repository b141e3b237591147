// Ctrl-C during a long render, as Blender and pbrt users expect: the first SIGINT or SIGTERM
// asks the render to stop after the sample pass in flight (the image of the samples reached
// is still written), and says so on stderr; a second one ends the process at once, through the
// temporaries' handler (engine/temp_file.h), so no half-written file is left either way.
#pragma once
#include <atomic>

namespace raio::app {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& stop_on_signals();
// The signal that set the flag (SIGINT, SIGTERM), 0 while none arrived.
int stop_signal();

}  // namespace raio::app
