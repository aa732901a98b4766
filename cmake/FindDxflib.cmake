# Finds dxflib, QCAD's DXF library (Debian: libdxflib-dev). Defines the imported target Dxflib::Dxflib
# (headers dl_dxf.h, dl_writer_ascii.h).
include(ImportedLibrary)
find_imported_library(Dxflib dl_dxf.h dxflib PATH_SUFFIX dxflib)
