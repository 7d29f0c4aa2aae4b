#include "trussplan/io/state_file.hpp"

#include <fmt/format.h>

#include <unordered_map>

#include "json_reading.hpp"

namespace trussplan::io {

std::vector<PieceId> read_state_string(std::string_view text, const std::string& source,
                                       const Structure& structure) {
  detail::JsonReader reader(source);
  const auto document = reader.parse(text);
  reader.require_format(document, "state", kStateFormatName, kStateFormatVersion);
  reader.reject_unknown_fields(document, {"format", "version", "installed", "notes"}, "");
  if (document.contains("notes")) reader.read_string(document["notes"], "notes");
  const auto& installed = reader.require(document, "installed", "");
  if (!installed.is_array()) {
    reader.fail("installed",
                "expected an array of piece labels [\"T^(0,0)\", \"P8(1,1)\", ...], "
                "got " +
                    detail::describe(installed));
  }
  std::unordered_map<std::string, PieceId> by_label;
  for (std::size_t id = 0; id < structure.pieces().size(); ++id)
    by_label.emplace(piece_label(structure.pieces()[id]), static_cast<PieceId>(id));
  std::vector<PieceId> pieces;
  for (std::size_t k = 0; k < installed.size(); ++k) {
    const std::string item = fmt::format("installed[{}]", k);
    const std::string label = reader.read_string(installed[k], item);
    const auto it = by_label.find(label);
    if (it == by_label.end()) {
      reader.fail(item, fmt::format("\"{}\" is no piece of the truss (pieces are named like "
                                    "\"T^(0,0)\", \"Tv(2,0)\", \"P8(1,1)\")",
                                    label));
    }
    for (PieceId p : pieces) {
      if (p == it->second) reader.fail(item, fmt::format("\"{}\" is listed twice", label));
    }
    pieces.push_back(it->second);
  }
  return pieces;
}

std::vector<PieceId> read_state_file(const std::filesystem::path& file,
                                     const Structure& structure) {
  return read_state_string(detail::read_input_file(file), file.string(), structure);
}

std::string state_file_text(const Structure& structure, const std::vector<PieceId>& pieces) {
  nlohmann::ordered_json j;
  j["format"] = kStateFormatName;
  j["version"] = kStateFormatVersion;
  auto& installed = j["installed"] = nlohmann::ordered_json::array();
  for (PieceId p : pieces)
    installed.push_back(piece_label(structure.piece(p)));
  return j.dump(2) + "\n";
}

}  // namespace trussplan::io
