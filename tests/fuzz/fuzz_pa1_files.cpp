// libFuzzer target: the PA1 readers (calbody, calreadings, empivot, optpivot, output1). The
// first byte picks the reader, the rest is the file. Each reads or throws InputError.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "helix/calibration/pa1_files.hpp"
#include "helix/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace helix::calibration;
  if (size == 0) return 0;
  const std::string path = helix::fuzz::write_input("pa1.txt", data + 1, size - 1);
  try {
    switch (data[0] % 5) {
      case 0: (void)read_calbody(path); break;
      case 1: (void)read_calreadings(path); break;
      case 2: (void)read_empivot(path); break;
      case 3: (void)read_optpivot(path); break;
      case 4: (void)format_output1(read_output1(path)); break;
    }
  } catch (const helix::InputError&) {
  }
  return 0;
}
