// Names of the tape instructions, from tape_ops.def.
#include "field/tape.h"

namespace felt {

const char* tape_op_name(TapeOp op) {
  switch (op) {
#define FELT_TAPE_OP(name, inputs, doc) \
  case TapeOp::name:                    \
    return #name;
#include "field/tape_ops.def"
#undef FELT_TAPE_OP
  }
  return "?";
}

}  // namespace felt
