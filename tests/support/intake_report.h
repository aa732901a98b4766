// Looking up one kind of defect or repair in an intake report, for the intake's tests.
#pragma once

#include <algorithm>

#include "core/mesh/intake.h"

namespace flatcut::testing {

// The report's defect of `kind`, or nullptr if it has none.
inline const Defect* find_defect(const IntakeReport& report, DefectKind kind) {
  auto it = std::find_if(report.defects.begin(), report.defects.end(), [&](const Defect& d) { return d.kind == kind; });
  return it == report.defects.end() ? nullptr : &*it;
}

// The report's repair of `kind`, or nullptr if it has none.
inline const Repair* find_repair(const IntakeReport& report, RepairKind kind) {
  auto it = std::find_if(report.repairs.begin(), report.repairs.end(), [&](const Repair& r) { return r.kind == kind; });
  return it == report.repairs.end() ? nullptr : &*it;
}

}  // namespace flatcut::testing
