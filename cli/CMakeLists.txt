add_executable(flatcut main.cpp job_arguments.cpp cut_command.cpp flatten_command.cpp info_command.cpp mesh_arguments.cpp option_values.cpp result_output.cpp)
target_link_libraries(flatcut PRIVATE flatcut_core flatcut_document flatcut_warnings)
