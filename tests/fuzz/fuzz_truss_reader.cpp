// Fuzz target: the truss reader (io::read_truss_string), and what `trussplan info` and the plan
// writer do with a truss it accepts. Any input must either be refused with an InputError (the
// one-line "FILE: ITEM: PROBLEM" of exit code 3) or give a Structure that the summary, the grid
// drawing and the writer handle and that reads back as the same truss. Anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "trussplan/io/errors.hpp"
#include "trussplan/io/summary.hpp"
#include "trussplan/io/truss_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const trussplan::Structure s = trussplan::io::read_truss_string(text, "fuzz.json");
    (void)trussplan::io::summary_text(s);
    (void)trussplan::io::summary_json(s).dump();
    const std::string written = trussplan::io::write_truss_json(s);
    const trussplan::Structure again = trussplan::io::read_truss_string(written, "written.json");
    if (trussplan::io::write_truss_json(again) != written) {
      std::fputs("a truss written and read back is written differently\n", stderr);
      std::abort();
    }
  } catch (const trussplan::io::InputError&) {
    // Refused with a message: what a bad file should get.
  }
  return 0;
}
