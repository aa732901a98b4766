# Finds Angus Johnson's Clipper 6 (Debian: libpolyclipping-dev). Defines the imported target
# Polyclipping::Polyclipping (header polyclipping/clipper.hpp).
include(ImportedLibrary)
find_imported_library(Polyclipping polyclipping/clipper.hpp polyclipping)
