# ecodrive_core: header-only helpers every room may use, with no dependencies
# (binary_io.h, checksum.h, child_process.h, csv_line.h, number_format.h, number_text.h; README.md).
add_library(ecodrive_core INTERFACE)
target_include_directories(ecodrive_core INTERFACE ${ECODRIVE_INCLUDES})
