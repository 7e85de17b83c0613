// Feeds arbitrary bytes to the analysis.json reader: it must return an
// analysis or throw InputError, and never crash, hang or leak.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const takeoff::io::AnalysisFile analysis = takeoff::io::ParseAnalysisJson(text);
    // What was accepted must write and read back unchanged.
    if (takeoff::io::ParseAnalysisJson(takeoff::io::AnalysisToJsonText(analysis)) != analysis) {
      __builtin_trap();
    }
  } catch (const takeoff::InputError&) {
  }
  return 0;
}
