find_package(nlohmann_json 3.11 REQUIRED)

# Wire formats of the core's results, shared by the service and the command-line tool.
add_library(flatcut_codec codec/report_json.cpp codec/result_json.cpp)
target_link_libraries(flatcut_codec PUBLIC flatcut_core nlohmann_json::nlohmann_json PRIVATE flatcut_warnings)
