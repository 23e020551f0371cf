add_library(ecodrive_config
  yaml_reader.cc
  config_loader.cc
)
target_include_directories(ecodrive_config PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_config PUBLIC yaml-cpp::yaml-cpp PRIVATE ecodrive_warnings)
# Where a relative data_dir is looked up when it is not below the current directory.
target_compile_definitions(ecodrive_config PRIVATE ECODRIVE_CHECKOUT_DIR="${ECODRIVE_ROOT}")
