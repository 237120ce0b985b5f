// The public C++ API of FELT in one include.
#pragma once

#include "felt/version.h"
#include "field/evaluate.h"
#include "field/eval_batch.h"
#include "field/field.h"
#include "field/tape.h"
#include "grid/cache.h"
#include "grid/vdb_io.h"
#include "math/domain.h"
#include "noise/noise_fields.h"
#include "util/error.h"
#include "util/parallel.h"
