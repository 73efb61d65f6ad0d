// Fuzzes the `key: value` config parser of the apps, then the typed getters on what it accepted.
#include "common/cli.hpp"
#include "fuzz_util.hpp"
#include "torrt/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = torrt::fuzz::scratchFile(".yaml", data, size);
  torrt::cli::Args args("fuzz", {{"map", "FILE", ""},
                                 {"start", "X,Y,Z", ""},
                                 {"seed", "N", ""},
                                 {"step-size", "M", ""},
                                 {"quiet", "", ""},
                                 {"config", "FILE", ""}});
  try {
    args.mergeConfigFile(path);
    if (args.has("start")) (void)args.vec3("start");
    if (args.has("seed")) (void)args.u64("seed", 0);
    if (args.has("step-size")) (void)args.num("step-size", 0);
  } catch (const torrt::Error&) {
  } catch (const torrt::cli::UsageError&) {
  }
  std::remove(path.c_str());
  return 0;
}
