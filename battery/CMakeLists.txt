# battery/: the discrepancy workflow's test battery (battery.h): synthetic measured data with a
# hidden effect, the workflow run on the files, the verdict scored. A library (for the small
# battery in make test, tests/battery) and the full battery's program (`make battery`).
add_library(kb_battery STATIC battery.cc)
target_include_directories(kb_battery PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kb_battery PUBLIC kb_engine)
add_executable(discrepancy_battery discrepancy_battery.cc)
target_link_libraries(discrepancy_battery PRIVATE kb_battery CLI11::CLI11 TBB::tbb)
