// The public C++ API of FELT in one include: fields and their derivatives, compiled
// evaluation, caches and .vdb files, noise, and the renderer. It includes no header of
// FELT's dependencies (TBB, OpenVDB, OpenEXR), so a program built against the installed
// library needs only libfelt (docs/engine.md#c-quick-start).
#pragma once

#include "felt/version.h"
#include "field/eval_batch.h"
#include "field/evaluate.h"
#include "field/field.h"
#include "field/tape.h"
#include "grid/cache.h"
#include "grid/vdb_io.h"
#include "math/domain.h"
#include "noise/noise_fields.h"
#include "render/image.h"
#include "render/renderer.h"
#include "util/error.h"
#include "util/thread_count.h"
