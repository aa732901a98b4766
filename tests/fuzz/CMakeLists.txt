# One libFuzzer target per reader; each also runs the intake on whatever the reader accepts.
foreach(format obj off ply stl)
  add_executable(fuzz_${format}_reader fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format}_reader PRIVATE FLATCUT_FUZZ_READER=read_${format}
                             FLATCUT_FUZZ_HEADER="core/io/${format}_reader.h")
  target_compile_options(fuzz_${format}_reader PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${format}_reader PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${format}_reader PRIVATE flatcut_core)
endforeach()
