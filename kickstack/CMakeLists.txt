# kickstack/: the 100 Hz controller, free of Bullet. Depends on robot_model only (the key-frame
# kick file is read with robot_model's TOML reader, which brings toml++).
kickbench_library(kb_kickstack PUBLIC kb_robot_model)
get_target_property(kb_ks_type kb_kickstack TYPE)
if(NOT kb_ks_type STREQUAL "INTERFACE_LIBRARY")
  target_compile_definitions(kb_kickstack PRIVATE
    KICKBENCH_KICKSTACK_DATA_DIR="${KICKBENCH_SOURCE_DIR}/kickstack/data")
endif()
