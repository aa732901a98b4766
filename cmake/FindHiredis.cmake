# Finds hiredis, Redis's C client (Debian: libhiredis-dev), for the job queue replicas share. Defines
# the imported target Hiredis::Hiredis (header hiredis/hiredis.h).
include(ImportedLibrary)
find_imported_library(Hiredis hiredis/hiredis.h hiredis)
