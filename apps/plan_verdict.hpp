// What `trussplan check` says of a plan beyond its validity, shared with the Python module:
// where a valid plan leaves the truss, and the verdict as `check --json` prints it.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"

namespace trussplan::apps {

/// Where a valid plan leaves the truss.
enum class PlanEnd { Complete, Partial, DeadEnd };

const char* to_string(PlanEnd end);

/// Complete when the plan does what its kind promises (the whole truss built, or a disassembly
/// down to its fixture); else partial, or, for a plan that builds, a dead end when by the rules
/// the truss can no longer be completed from where it stops.
PlanEnd plan_end(const io::PlanDocument& plan);

/// The verdict on `plan` (read from `file`) as `check --json` prints it; `end` for a valid plan.
nlohmann::ordered_json verdict_json(const std::string& file, const io::PlanDocument& plan,
                                    const io::PlanVerdict& verdict, std::optional<PlanEnd> end);

}  // namespace trussplan::apps
