// libFuzzer target: the sweep file reader and the expansion of its variants (generators,
// parameters, Set expressions), not their runs. The one accepted failure is a SceneError;
// anything else is a finding. The input is placed at SORO_FUZZ_SWEEP_PATH.
#include "core/Diagnostics.h"
#include "sweep/SweepFile.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const soro::sweep::SweepFile sweep = soro::sweep::readSweepText(text, SORO_FUZZ_SWEEP_PATH);
        soro::sweep::makeVariants(sweep);
    } catch (const soro::SceneError&) {
    }
    return 0;
}
