// server/api/openapi.json (the API described as OpenAPI 3.0), compiled in at build time.
#pragma once

namespace flatcut::api {

extern const char* const openapi_document;

}  // namespace flatcut::api
