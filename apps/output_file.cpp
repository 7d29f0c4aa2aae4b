#include "output_file.hpp"

#include <iostream>

#include "trussplan/io/atomic_write.hpp"

namespace trussplan::apps {

void write_output(const std::string& file, std::string_view contents) {
  if (is_stdout(file)) {
    std::cout << contents;
    return;
  }
  io::write_file_atomically(file, contents);
}

}  // namespace trussplan::apps
