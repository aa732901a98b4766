# The libFuzzer targets (clang-14, ASan + UBSan; tests/fuzz/run.sh runs them).
function(flatcut_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

# One per reader; each also runs the intake on whatever the reader accepts.
foreach(format obj off ply stl)
  flatcut_fuzzer(fuzz_${format}_reader fuzz_reader.cpp flatcut_core)
  target_compile_definitions(fuzz_${format}_reader PRIVATE FLATCUT_FUZZ_READER=read_${format}
                             FLATCUT_FUZZ_HEADER="core/io/${format}_reader.h")
endforeach()
# Format detection, then the reader it picks and the intake.
flatcut_fuzzer(fuzz_mesh_format fuzz_mesh_format.cpp flatcut_core)

if(FLATCUT_SERVICE)
  find_package(ZLIB REQUIRED)
  # The service's request parsing (JSON envelope, protobuf, query, embedded files), base64, the job
  # store's start-up scan of a segment file.
  flatcut_fuzzer(fuzz_job_request fuzz_job_request.cpp flatcut_service)
  flatcut_fuzzer(fuzz_base64 fuzz_base64.cpp flatcut_service)
  flatcut_fuzzer(fuzz_job_store fuzz_job_store.cpp flatcut_service ZLIB::ZLIB)
  # The HTTP adapter's framing, over loopback sockets to a listener in the fuzzer's process.
  flatcut_fuzzer(fuzz_http_framing fuzz_http_framing.cpp flatcut_service)
endif()
