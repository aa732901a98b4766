// JSON form of the intake's findings and of core errors, as the result document's "input" section and
// the CLI's --json output use them.
#pragma once

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/mesh/intake.h"

namespace flatcut {

// {"code", "count", "detail", "faces"?, "vertices"?, "edges"?}; element lists only when non-empty.
nlohmann::json to_json(const Defect& defect);
nlohmann::json to_json(const Repair& repair);
// {"vertices", "edges", "faces", "boundary_loops", "euler_characteristic", "genus"}
nlohmann::json to_json(const ComponentInfo& component);
// {"vertices", "faces", "components", "boundary_loops", "repairs": [...], "defects": [...]} of a cleaned
// mesh: counts of the cleaned mesh, findings of the intake.
nlohmann::json input_summary_json(const IntakeResult& intake);
// {"code", "detail", "line"?, "face"?, "vertex"?, "defects"?} for any core error.
nlohmann::json error_json(const Error& error);

}  // namespace flatcut
