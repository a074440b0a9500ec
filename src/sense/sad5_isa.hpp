// Which build of the SAD5 kernel runs (private to src/sense and its tests): the tests run
// both the portable and the AVX2 build on the same input and require identical output.
#pragma once

namespace harmex::sense::sad5_detail {

enum class Isa { kAuto, kPortable };

/// kAuto: the AVX2 build where this build has one and the processor runs it; kPortable:
/// always the portable build. Not thread-safe; for tests only.
void set_isa(Isa isa);
/// Whether this build has an AVX2 kernel and the processor runs it.
bool avx2_available();

}  // namespace harmex::sense::sad5_detail
