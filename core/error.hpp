#pragma once
// Error kinds that map to the CLI's exit status (docs/cli.md#exit-status).
#include <stdexcept>
#include <string>

namespace rlnav {

// Bad input from a user file or argument: exit 2. The message names the file, key or line.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A valid question without an answer (for example no path): exit 3.
struct NoAnswer : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace rlnav

// Invariant checks that stay on in Release builds (NDEBUG does not remove them).
#define RLNAV_CHECK(cond)                                                                   \
  do {                                                                                      \
    if (!(cond)) ::rlnav::detail::check_failed(#cond, __FILE__, __LINE__);                 \
  } while (0)

namespace rlnav::detail {
[[noreturn]] void check_failed(const char* cond, const char* file, int line);
}
