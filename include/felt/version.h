// FELT's version string.
#pragma once

#define FELT_VERSION "0.1.0"
