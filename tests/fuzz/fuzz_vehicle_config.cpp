// Fuzz target: the strict YAML reading of src/model (load_vehicle, FieldReader).
//
// The input is the text of a vehicle file. Bad input must be an InputError; an
// accepted file must give parameters that pass validate().
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "model/vehicle.hpp"

using namespace advroad;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::scratch_file("vehicle.yaml");
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  VehicleParams p;
  if (!fuzz::accepts([&] { p = load_vehicle(path); })) return 0;
  fuzz::check(fuzz::accepts([&] { validate(p, path); }), "load_vehicle returned parameters validate() rejects");
  return 0;
}
