#pragma once
/// Object ids become MLN constants. A valid constant starts with an upper-case ASCII letter or a
/// digit and continues with letters, digits and `_`; such ids are used unchanged. Any other id is
/// mapped: every character other than [A-Za-z0-9_] becomes `_`, a leading lower-case letter is
/// upper-cased, and a leading `_` gets the prefix `O`. ("cup-1" -> "Cup_1", "_a" -> "O_a",
/// "1" -> "1".) The loader rejects a scene in which two ids map to the same constant, so the
/// mapping is injective on every scene it accepts.

#include <string>

namespace ksmc::scene {

/// True when `id` can be written as an MLN constant without quotes.
bool is_valid_mln_constant(const std::string& id);
/// The constant for an id (the rule above). `id` must not be empty.
std::string mln_constant_for_id(const std::string& id);

}  // namespace ksmc::scene
