// libFuzzer target for the hand file (`plan-hand --hand FILE`: robot::load_hand, a URDF read by
// liburdfdom and checked against the layouts our kinematics assume, src/robot/hand_file.cpp).
// A refusal is InputError; anything else (InternalError, another exception, a sanitizer report,
// a hang) is a finding.
#include "fuzz_file.h"

#include "prehend/error.h"
#include "prehend/robot/hand_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = prehend::fuzz::bytes_to_file(data, size, "urdf");
  if (path.empty()) return 0;
  try {
    (void)prehend::robot::load_hand(path);
  } catch (const prehend::InputError&) {
    // refused with a message naming the file
  }
  return 0;
}
