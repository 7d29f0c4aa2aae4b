// What every JSON reader of io/ shares (internal to the library): the parse that refuses repeated
// keys, item paths ("tasks[3].direction"), and typed field reads that throw InputError naming the
// source, the item and what was found instead.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "trussplan/core/cell.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/facility.hpp"
#include "trussplan/io/errors.hpp"

namespace trussplan::io::detail {

using nlohmann::json;

/// The whole text of an input file; InputError naming the file when it is a directory or cannot be
/// opened or read.
std::string read_input_file(const std::filesystem::path& file);

/// "a, b, c".
std::string join(std::initializer_list<std::string_view> words);

/// "string \"abc\"", "number 1.5", "array [0,1]": what was found where something else was expected.
std::string describe(const json& value);

/// "parent.key" ("key" at the top level) and "parent[index]": how items are named in errors.
std::string field_path(const std::string& parent, std::string_view key);
std::string index_path(const std::string& parent, std::size_t index);

/// The item `item` of a document embedded at `parent` ("truss" + "nodes[2].layer" gives
/// "truss.nodes[2].layer"). Items that are not field paths, such as a model's "node (1,0)" or a
/// parse position, follow after a colon ("truss: node (1,0)"); an empty item names `parent`.
std::string nested_item(const std::string& parent, const std::string& item);

/// Cell indices beyond this are refused, so that lattice arithmetic on them cannot overflow.
inline constexpr std::int64_t kMaxCellIndex = 1'000'000;

/// Reads one parsed document, throwing InputError(source, item, problem) on the first problem.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  /// Parses `text`, refusing keys repeated within one object: JSON itself would silently keep only
  /// the last of them.
  json parse(std::string_view text) const;

  [[noreturn]] void fail(const std::string& item, const std::string& problem) const;

  /// object[key], or an error "required field is missing" + hint naming path.key.
  const json& require(const json& object, std::string_view key, const std::string& path,
                      std::string_view hint = "") const;
  void reject_unknown_fields(const json& object, std::initializer_list<std::string_view> known,
                             const std::string& path) const;
  void reject_unknown_fields(const json& object, std::span<const std::string_view> known,
                             const std::string& path) const;

  /// Checks that `document` is an object with "format": format_name and "version":
  /// format_version, before anything else (for a file of some other kind that is the problem to
  /// report). `kind` names the file kind in messages ("truss", "plan").
  void require_format(const json& document, std::string_view kind, std::string_view format_name,
                      int format_version) const;

  std::int64_t read_integer(const json& value, const std::string& item) const;
  double read_number(const json& value, const std::string& item) const;
  std::string read_string(const json& value, const std::string& item) const;
  /// A grid cell [i, j], each index within +-kMaxCellIndex.
  Cell read_cell(const json& value, const std::string& item) const;

 private:
  std::string source_;
};

/// A parsed truss document (the whole file, or one embedded in another file); items in errors are
/// paths within `document`. Defined in truss_file.cpp.
Structure read_truss_document(const json& document, const std::string& source);

/// A parsed facility document (the whole file, or one embedded in another file); items in errors
/// are paths within `document`. Defined in facility_file.cpp.
Facility read_facility_document(const json& document, const std::string& source);

}  // namespace trussplan::io::detail
