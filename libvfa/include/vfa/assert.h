#pragma once

/// @file
/// Error macros (Drake's THROW_UNLESS / DEMAND / ASSERT).
///
/// - `VFA_THROW_UNLESS(cond, stream_expr)`: caller mistakes. Throws `std::invalid_argument` whose
///   message is the streamed expression, which by convention starts with the method name:
///   `VFA_THROW_UNLESS(n > 0, "RbfNetwork::AddNeuron(): n is " << n << ", expected > 0");`
/// - `VFA_THROW_LOGIC_UNLESS(cond, stream_expr)`: a call in the wrong state (`std::logic_error`).
/// - `VFA_DEMAND(cond)`: a broken internal invariant. Always on; aborts with file and line.
/// - `VFA_ASSERT(cond)`: like `VFA_DEMAND`, in debug builds only (hot loops).

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#define VFA_THROW_UNLESS(cond, stream_expr)      \
  do {                                           \
    if (!(cond)) {                               \
      std::ostringstream vfa_message_stream_;    \
      vfa_message_stream_ << stream_expr;        \
      throw std::invalid_argument(vfa_message_stream_.str()); \
    }                                            \
  } while (false)

#define VFA_THROW_LOGIC_UNLESS(cond, stream_expr) \
  do {                                            \
    if (!(cond)) {                                \
      std::ostringstream vfa_message_stream_;     \
      vfa_message_stream_ << stream_expr;         \
      throw std::logic_error(vfa_message_stream_.str()); \
    }                                             \
  } while (false)

#define VFA_DEMAND(cond)                                                             \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::fprintf(stderr, "vfa: internal invariant failed at %s:%d: %s\n", __FILE__, \
                   __LINE__, #cond);                                                 \
      std::abort();                                                                  \
    }                                                                                \
  } while (false)

#ifdef NDEBUG
#define VFA_ASSERT(cond) \
  do {                   \
  } while (false)
#else
#define VFA_ASSERT(cond) VFA_DEMAND(cond)
#endif
