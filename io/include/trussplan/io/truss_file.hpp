// The JSON truss format (docs/truss-format.md): nodes by cell and layer, optional explicit struts,
// optional turntable origin, name and notes. Units are always derived by core, never read.
//
// Readers check everything and throw InputError ("FILE: ITEM: PROBLEM") on the first problem, so
// a Structure that comes out of them can be trusted. Unknown fields are errors: a misspelt field
// must not silently leave the model different from what its author meant.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "trussplan/core/structure.hpp"
#include "trussplan/io/errors.hpp"

namespace trussplan::io {

inline constexpr std::string_view kTrussFormatName = "trussplan-truss";
inline constexpr int kTrussFormatVersion = 1;

/// Reads and validates a truss file; error messages name `file` as given.
Structure read_truss_file(const std::filesystem::path& file);

/// Reads and validates truss JSON text; error messages name `source_name` as the file.
Structure read_truss_string(std::string_view text, const std::string& source_name);

/// The truss as JSON text in the format above, one node or strut per line. Struts are written only
/// when they are not every lattice strut between the nodes; the turntable origin only when it was
/// given (as the cell it was given as, if any). read_truss_string(write_truss_json(s)) rebuilds
/// the same nodes, struts, units, name, notes, geometry and origin.
std::string write_truss_json(const Structure& structure);

}  // namespace trussplan::io
