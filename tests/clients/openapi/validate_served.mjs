// Fetches the OpenAPI document a running flatcutd serves (at $FLATCUT_URL) and validates it against the
// OpenAPI 3.0 schema with @apidevtools/swagger-parser, the validator client generators use. Exits 1 with
// the validator's message on any fault.
import SwaggerParser from "@apidevtools/swagger-parser";

const url = `${process.env.FLATCUT_URL}/v1/openapi.json`;
const response = await fetch(url);
if (!response.ok) throw new Error(`GET ${url}: ${response.status}`);
const document = await response.json();
try {
  const api = await SwaggerParser.validate(document);
  console.log(`${url}: valid OpenAPI ${api.openapi}, ${Object.keys(api.paths).length} paths`);
} catch (error) {
  console.error(`${url}: ${error.message}`);
  process.exit(1);
}
