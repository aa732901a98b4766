# Finds cairo with its PDF surface (Debian: libcairo2-dev). Defines the imported target Cairo::Cairo
# (headers cairo.h, cairo-pdf.h).
include(ImportedLibrary)
find_imported_library(Cairo cairo-pdf.h cairo PATH_SUFFIX cairo)
