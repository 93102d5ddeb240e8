#include "scene/model/constant_name.hpp"

namespace ksmc::scene {
namespace {

bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word(char c) { return is_upper(c) || is_lower(c) || is_digit(c) || c == '_'; }

}  // namespace

bool is_valid_mln_constant(const std::string& id) {
  if (id.empty() || !(is_upper(id[0]) || is_digit(id[0]))) return false;
  for (char c : id)
    if (!is_word(c)) return false;
  return true;
}

std::string mln_constant_for_id(const std::string& id) {
  if (is_valid_mln_constant(id)) return id;
  std::string out;
  out.reserve(id.size() + 1);
  for (char c : id) out.push_back(is_word(c) ? c : '_');
  if (out.empty()) return "O_";
  if (is_lower(out[0]))
    out[0] = static_cast<char>(out[0] - 'a' + 'A');
  else if (out[0] == '_')
    out.insert(out.begin(), 'O');
  return out;
}

}  // namespace ksmc::scene
