// libFuzzer target over the scenario reader: parseScenario(text) on any bytes.
// The promise it checks: bad input is an InputError (one line, exit 2 in the
// CLI) and nothing else: any other exception escaping, a crash, a leak, an
// ASan or UBSan report, a hang or an out-of-memory is a finding. Built only
// with -DSNAKESIM_FUZZ=ON and clang (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "snakesim/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const snakesim::Scenario sc = snakesim::parseScenario(text, "fuzz.yaml");
    // the resolved scenario must read back (docs: "loading it again gives the same scenario")
    (void)snakesim::parseScenario(snakesim::resolvedYaml(sc), "resolved.yaml");
  } catch (const snakesim::InputError&) {
    // the promised way to say no
  }
  return 0;
}
