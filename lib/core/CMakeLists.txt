# ecodrive_core: header-only helpers every room may use, with no dependencies
# (binary_io.h: the binary (de)serialisation of saved state).
add_library(ecodrive_core INTERFACE)
target_include_directories(ecodrive_core INTERFACE ${ECODRIVE_INCLUDES})
