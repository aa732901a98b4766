# The product's documents: the job parameter table, the JSON form of the result document, its reports
# and errors, and a pattern made again from a stored result. Core and nlohmann_json only, so that the
# command-line tool builds without the service's stack.
find_package(nlohmann_json 3.11 REQUIRED)
add_library(flatcut_document job_parameters.cpp report_json.cpp result_json.cpp stored_pattern.cpp)
target_link_libraries(flatcut_document PUBLIC flatcut_core nlohmann_json::nlohmann_json PRIVATE flatcut_warnings)
