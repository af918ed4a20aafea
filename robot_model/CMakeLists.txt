# robot_model/: the immutable NAO description, kinematics, the PT2 motor model and its
# identification. Depends on Eigen, urdfdom and TinyXML (its XML parser: the joint tree is checked
# first), toml++ (the sidecar; toml_reader.h is public) and Ceres (identification).
kickbench_library(kb_robot_model
  PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus kb_text
  PRIVATE ${urdfdom_LIBRARIES} tinyxml Ceres::ceres)
get_target_property(kb_rm_type kb_robot_model TYPE)
if(NOT kb_rm_type STREQUAL "INTERFACE_LIBRARY")
  target_include_directories(kb_robot_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  target_compile_definitions(kb_robot_model PUBLIC
    KICKBENCH_DEFAULT_DATA_DIR="${KICKBENCH_SOURCE_DIR}/robot_model/data")
endif()
