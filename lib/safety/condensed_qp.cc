#include "lib/safety/condensed_qp.h"

namespace ecodrive {

int CondensedQp::ShiftedRow(int row) const {
  // A state or input row of stage i becomes the same row of stage i − 1 after a shift;
  // terminal and tube rows stay what they are.
  if (row < input_offset) return row >= rows_per_stage ? row - rows_per_stage : -1;
  if (row < terminal_offset) return row >= input_offset + 2 ? row - 2 : -1;
  return row;
}

}  // namespace ecodrive
